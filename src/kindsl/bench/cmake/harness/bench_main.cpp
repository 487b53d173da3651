// kindsl benchmark: kindsl-generated dynamics against Pinocchio, same states.
//
//   kb_bench DATA_DIR OUT.json
//
// DATA_DIR (written by kindsl.bench) holds meta.txt, model.bin (a serialised
// pinocchio::Model) and the states as raw little-endian doubles, in both
// conventions: pin_* for Pinocchio, ours_* for kindsl. For each function the
// program first checks every implementation against Pinocchio on all the
// states (outputs mapped into our convention), then times it: one warm-up
// pass, then R repetitions of one pass over the N states, interleaving the
// implementations chunk by chunk (N/10 states) so that drift hits all alike. The JSON holds every
// repetition's ns per call; the driver takes medians and refuses to report a
// speed for an implementation that failed the check.

#include <pinocchio/multibody.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_pinocchio.h"  // Pinocchio's algorithms, compiled with our flags
#include "kb_api.h"

extern "C" const kb_impl* const kb_impls[];  // null-terminated, from kb_impls.c
void kb_load_model(pinocchio::Model& model, const std::string& path);  // bench_model.cpp

kb_pin_algorithms kb_pin;  // filled by the pin_<function>.cpp files linked in

namespace {

// Whether the program has Pinocchio's side of fn (a pin_<fn>.cpp, CMake's KB_FUNCTIONS).
bool pin_built(const std::string& fn) {
  if (fn == "rnea") return kb_pin.rnea != nullptr;
  if (fn == "crba") return kb_pin.crba != nullptr;
  if (fn == "aba") return kb_pin.aba != nullptr;
  if (fn == "fk") return kb_pin.frames_fk != nullptr;
  if (fn == "jac") return kb_pin.fk != nullptr && kb_pin.frame_jacobian != nullptr;
  if (fn == "rnea_derivatives") return kb_pin.rnea_derivatives != nullptr;
  if (fn == "aba_derivatives") return kb_pin.aba_derivatives != nullptr;
  throw std::runtime_error("unknown function " + fn);
}

using Vec = Eigen::VectorXd;
using Clock = std::chrono::steady_clock;

volatile double g_sink = 0.0;  // outputs are summed here so no call is dead code

struct Meta {
  std::map<std::string, std::vector<std::string>> kv;
  const std::vector<std::string>& get(const std::string& k) const {
    auto it = kv.find(k);
    if (it == kv.end()) throw std::runtime_error("meta.txt: missing key " + k);
    return it->second;
  }
  long integer(const std::string& k) const { return std::stol(get(k).at(0)); }
  std::vector<long> integers(const std::string& k) const {
    std::vector<long> out;
    for (const auto& s : get(k)) out.push_back(std::stol(s));
    return out;
  }
  bool has(const std::string& k) const { return kv.count(k) != 0; }
};

Meta read_meta(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  Meta m;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::string key, tok;
    if (!(ss >> key)) continue;
    auto& vals = m.kv[key];
    while (ss >> tok) vals.push_back(tok);
  }
  return m;
}

std::vector<double> read_doubles(const std::string& path, size_t count) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::vector<double> v(count);
  in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(count * sizeof(double)));
  if (static_cast<size_t>(in.gcount()) != count * sizeof(double))
    throw std::runtime_error(path + ": expected " + std::to_string(count) + " doubles");
  return v;
}

std::vector<Vec> split(const std::vector<double>& flat, long n, long width) {
  std::vector<Vec> out(static_cast<size_t>(n));
  for (long i = 0; i < n; ++i) out[i] = Eigen::Map<const Vec>(flat.data() + i * width, width);
  return out;
}

// The full symmetric matrix of one whose upper triangle Pinocchio fills (crba, M of
// computeRNEADerivatives).
Eigen::MatrixXd symmetric(const Eigen::MatrixXd& upper) {
  Eigen::MatrixXd M = upper.triangularView<Eigen::Upper>();
  M.triangularView<Eigen::StrictlyLower>() = M.transpose();
  return M;
}

// dtau_dgravity (m x 3, row-major, at `x`) times skew(g), in place: a floating base's
// orientation columns of Pinocchio's dtau_dq (kindsl.algorithms.derivatives).
void times_skew(double* x, long m, const double* g) {
  const double S[3][3] = {{0.0, -g[2], g[1]}, {g[2], 0.0, -g[0]}, {-g[1], g[0], 0.0}};
  for (long r = 0; r < m; ++r) {
    const double d[3] = {x[3 * r], x[3 * r + 1], x[3 * r + 2]};
    for (int k = 0; k < 3; ++k) x[3 * r + k] = d[0] * S[0][k] + d[1] * S[1][k] + d[2] * S[2][k];
  }
}

struct Check {
  double max_rel = 0.0, max_abs = 0.0;
  long worst = -1;
  std::vector<double> worst_ours, worst_ref;
};

void compare(Check& c, long state, const double* ours, const std::vector<double>& ref) {
  double diff = 0.0, scale = 0.0;
  for (size_t i = 0; i < ref.size(); ++i) {
    diff = std::max(diff, std::abs(ours[i] - ref[i]));
    scale = std::max(scale, std::abs(ref[i]));
  }
  // A NaN anywhere must fail the check, not slip through max().
  for (size_t i = 0; i < ref.size(); ++i)
    if (!std::isfinite(ours[i])) diff = INFINITY;
  const double rel = diff / std::max(scale, 1e-300);
  if (rel > c.max_rel || c.worst < 0) {
    if (rel > c.max_rel) c.max_rel = rel;
    c.worst = state;
    c.worst_ours.assign(ours, ours + ref.size());
    c.worst_ref = ref;
  }
  c.max_abs = std::max(c.max_abs, diff);
}

std::string json_list(const std::vector<double>& v) {
  std::ostringstream ss;
  ss.precision(17);
  ss << "[";
  for (size_t i = 0; i < v.size(); ++i) {
    ss << (i ? ", " : "");
    if (std::isfinite(v[i])) ss << v[i];
    else ss << "null";  // JSON has no NaN
  }
  ss << "]";
  return ss.str();
}

std::string json_num(double x) {
  if (!std::isfinite(x)) return "1e308";
  std::ostringstream ss;
  ss.precision(17);
  ss << x;
  return ss.str();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: kb_bench DATA_DIR OUT.json\n";
    return 2;
  }
  const std::string dir = argv[1];
  try {
    const Meta meta = read_meta(dir + "/meta.txt");
    const long N = meta.integer("n_states"), R = meta.integer("reps");
    const long nq = meta.integer("nq"), nv = meta.integer("nv"), n = meta.integer("n");
    const bool floating = meta.integer("floating") != 0;
    const long nb = floating ? 6 : 0;  // our tangent size is nb + n
    const std::vector<long> omap = meta.integers("omap");  // ours tangent index -> Pinocchio's
    const std::vector<long> fk_frames = meta.integers("fk_frames");  // Pinocchio frame ids
    const long jac_frame = meta.integer("jac_frame");
    std::vector<std::string> functions = meta.get("functions");
    for (const std::string& fn : functions)
      if (!pin_built(fn))
        throw std::runtime_error("Pinocchio's " + fn + " is not in this build (KB_FUNCTIONS)");
    if (static_cast<long>(omap.size()) != nb + n) throw std::runtime_error("omap size");

    pinocchio::Model model;
    kb_load_model(model, dir + "/model.bin");
    if (model.nq != nq || model.nv != nv) throw std::runtime_error("model.bin does not match meta");
    pinocchio::Data data(model);

    const auto pin_q = split(read_doubles(dir + "/pin_q.bin", N * nq), N, nq);
    const auto pin_v = split(read_doubles(dir + "/pin_v.bin", N * nv), N, nv);
    const auto pin_a = split(read_doubles(dir + "/pin_a.bin", N * nv), N, nv);
    const auto pin_tau = split(read_doubles(dir + "/pin_tau.bin", N * nv), N, nv);
    std::vector<Ref> rq, rv, ra, rtau;
    for (long i = 0; i < N; ++i) {
      rq.emplace_back(pin_q[i]);
      rv.emplace_back(pin_v[i]);
      ra.emplace_back(pin_a[i]);
      rtau.emplace_back(pin_tau[i]);
    }
    const auto oq = read_doubles(dir + "/ours_q.bin", N * n);
    const auto oqd = read_doubles(dir + "/ours_qd.bin", N * n);
    const auto oqdd = read_doubles(dir + "/ours_qdd.bin", N * n);
    const auto otau = read_doubles(dir + "/ours_tau.bin", N * n);
    const auto ovb = read_doubles(dir + "/ours_vb.bin", N * 6);
    const auto oab = read_doubles(dir + "/ours_ab.bin", N * 6);
    const auto og = read_doubles(dir + "/ours_g.bin", N * 3);
    std::vector<kb_state> states(static_cast<size_t>(N));
    for (long i = 0; i < N; ++i)
      states[i] = {oq.data() + i * n,  oqd.data() + i * n,  oqdd.data() + i * n, otau.data() + i * n,
                   ovb.data() + i * 6, oab.data() + i * 6, og.data() + i * 3};

    pinocchio::Data::Matrix6x J = pinocchio::Data::Matrix6x::Zero(6, nv);
    const pinocchio::FrameIndex fid = static_cast<pinocchio::FrameIndex>(jac_frame);

    // Rows of a Pinocchio matrix in our order, its columns of our tangent indices
    // [c0, c0 + cols) (omap: ours -> Pinocchio's; our first three of a floating base are
    // Pinocchio's base rotation).
    auto append = [&](std::vector<double>& out, const Eigen::MatrixXd& A, long c0, long cols) {
      for (long r = 0; r < nb + n; ++r)
        for (long c = c0; c < c0 + cols; ++c) out.push_back(A(omap[r], omap[c]));
    };
    // Pinocchio's outputs, mapped into our convention (for the check only).
    auto base_rotation = [&]() -> Eigen::Matrix3d {
      return floating ? data.oMi[1].rotation() : Eigen::Matrix3d::Identity();
    };
    auto pin_mapped = [&](const std::string& fn, long i) -> std::vector<double> {
      const long m = nb + n;
      std::vector<double> out;
      if (fn == "rnea") {
        kb_pin.rnea(model, data, rq[i], rv[i], ra[i]);
        for (long k = 0; k < m; ++k) out.push_back(data.tau[omap[k]]);
      } else if (fn == "aba") {
        kb_pin.aba(model, data, rq[i], rv[i], rtau[i]);
        for (long k = 0; k < m; ++k) out.push_back(data.ddq[omap[k]]);
      } else if (fn == "crba") {
        kb_pin.crba(model, data, rq[i]);
        append(out, symmetric(data.M), 0, m);
      } else if (fn == "rnea_derivatives") {
        // The base pose's columns of dtau_dq: translation zero (uniform gravity), rotation
        // compared with ours' dtau_dgravity @ skew(g) (ours_mapped).
        kb_pin.rnea_derivatives(model, data, rq[i], rv[i], ra[i]);
        append(out, data.dtau_dq, nb, n);
        append(out, data.dtau_dv, 0, m);
        append(out, symmetric(data.M), 0, m);
        if (floating) append(out, data.dtau_dq, 0, 3);
      } else if (fn == "aba_derivatives") {
        // The base pose's columns of ddq_dq are not compared: [0; skew(g); 0], constant.
        kb_pin.aba_derivatives(model, data, rq[i], rv[i], rtau[i]);
        for (long k = 0; k < m; ++k) out.push_back(data.ddq[omap[k]]);
        append(out, data.ddq_dq, nb, n);
        append(out, data.ddq_dv, 0, m);
        append(out, data.Minv, nb, n);
      } else if (fn == "fk") {
        kb_pin.frames_fk(model, data, pin_q[i]);
        const pinocchio::SE3 oMb = floating ? data.oMi[1] : pinocchio::SE3::Identity();
        for (long f : fk_frames) {
          const Eigen::Matrix4d bMf = oMb.actInv(data.oMf[static_cast<size_t>(f)]).toHomogeneousMatrix();
          for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c) out.push_back(bMf(r, c));
        }
      } else if (fn == "jac") {
        kb_pin.fk(model, data, rq[i]);
        const Eigen::Matrix3d Rt = base_rotation().transpose();
        J.setZero();
        kb_pin.frame_jacobian(model, data, pin_q[i], fid, J);
        // Pinocchio rows are [linear; angular] in world axes; ours [angular; linear] in base axes.
        Eigen::MatrixXd Jo(6, n);
        for (long k = 0; k < n; ++k) {
          const long c = omap[nb + k];
          Jo.block<3, 1>(0, k) = Rt * J.block<3, 1>(3, c);
          Jo.block<3, 1>(3, k) = Rt * J.block<3, 1>(0, c);
        }
        for (long r = 0; r < 6; ++r)
          for (long c = 0; c < n; ++c) out.push_back(Jo(r, c));
        J.setZero();
      }
      return out;
    };
    // Ours, as the check compares it with pin_mapped (in place).
    auto ours_mapped = [&](const std::string& fn, long i, std::vector<double>& got) {
      const long m = nb + n;
      if (fn == "rnea_derivatives" && floating)
        times_skew(got.data() + m * n + 2 * m * m, m, og.data() + i * 3);
    };

    std::vector<const kb_impl*> impls;
    for (const kb_impl* const* p = kb_impls; *p; ++p) impls.push_back(*p);
    for (const kb_impl* im : impls) im->prepare(states.data(), N);
    auto ours_fn = [](const kb_impl* im, const std::string& fn) -> const kb_fn_entry* {
      if (fn == "rnea") return im->rnea;
      if (fn == "crba") return im->crba;
      if (fn == "aba") return im->aba;
      if (fn == "fk") return im->fk;
      if (fn == "jac") return im->jac;
      if (fn == "rnea_derivatives") return im->rnea_derivatives;
      if (fn == "aba_derivatives") return im->aba_derivatives;
      return nullptr;
    };

    std::ostringstream js;
    js << "{\n  \"pinocchio_version\": \"" << PINOCCHIO_VERSION << "\",\n"
       << "  \"eigen_version\": \"" << EIGEN_WORLD_VERSION << "." << EIGEN_MAJOR_VERSION << "."
       << EIGEN_MINOR_VERSION << "\",\n"
       << "  \"compiler\": \"" << __VERSION__ << "\",\n"
       << "  \"n_states\": " << N << ", \"reps\": " << R << ",\n  \"functions\": [\n";
    bool first_fn = true;
    for (const std::string& fn : functions) {
      // A runner times one pass over the N states; the call inside the pass is
      // direct (no std::function per call), so only the function itself is timed.
      // A runner times states [lo, hi) and returns the nanoseconds it took.
      struct Runner { std::string name; std::function<double(long, long)> pass; std::vector<double> ns; Check check; bool checked; };
      auto timed = [](auto&& call) {
        return [call](long lo, long hi) {
          double acc = 0.0;
          const auto t0 = Clock::now();
          for (long i = lo; i < hi; ++i) acc += call(i);
          const auto t1 = Clock::now();
          g_sink = g_sink + acc;
          return std::chrono::duration<double, std::nano>(t1 - t0).count();
        };
      };
      std::vector<Runner> runners;
      std::function<double(long, long)> pin_pass;
      if (fn == "rnea") pin_pass = timed([&](long i) { kb_pin.rnea(model, data, rq[i], rv[i], ra[i]); return data.tau[0]; });
      else if (fn == "crba") pin_pass = timed([&](long i) { kb_pin.crba(model, data, rq[i]); return data.M(0, 0); });
      else if (fn == "aba") pin_pass = timed([&](long i) { kb_pin.aba(model, data, rq[i], rv[i], rtau[i]); return data.ddq[0]; });
      else if (fn == "fk") pin_pass = timed([&](long i) { kb_pin.frames_fk(model, data, pin_q[i]); return data.oMf[model.nframes - 1].translation()[0]; });
      else if (fn == "jac") pin_pass = timed([&](long i) { kb_pin.frame_jacobian(model, data, pin_q[i], fid, J); return J(0, nv - 1); });
      else if (fn == "rnea_derivatives") pin_pass = timed([&](long i) { kb_pin.rnea_derivatives(model, data, rq[i], rv[i], ra[i]); return data.dtau_dq(0, nv - 1); });
      else if (fn == "aba_derivatives") pin_pass = timed([&](long i) { kb_pin.aba_derivatives(model, data, rq[i], rv[i], rtau[i]); return data.ddq_dq(0, nv - 1); });
      else throw std::runtime_error("unknown function " + fn);
      runners.push_back({"pinocchio", pin_pass, {}, {}, false});
      for (const kb_impl* im : impls) {
        const kb_fn_entry* e = ours_fn(im, fn);
        if (!e) continue;
        auto run = e->run;
        Runner r{im->name, timed([run](long i) { return run(i); }), {}, {}, true};
        // Check every state before any timing.
        std::vector<double> got(static_cast<size_t>(e->size));
        for (long i = 0; i < N; ++i) {
          const std::vector<double> ref = pin_mapped(fn, i);
          if (static_cast<long>(ref.size()) != e->size)
            throw std::runtime_error(fn + ": output size " + std::to_string(e->size) + " of " + im->name +
                                     " but Pinocchio gives " + std::to_string(ref.size()));
          std::fill(got.begin(), got.end(), NAN);
          run(i);
          e->read(got.data());
          ours_mapped(fn, i, got);
          compare(r.check, i, got.data(), ref);
        }
        runners.push_back(std::move(r));
      }
      for (auto& r : runners) r.pass(0, N);  // warm-up
      // One repetition is one pass over the N states by every implementation,
      // taken in chunks of N/10 states, the implementations alternating chunk
      // by chunk: on a shared machine, every implementation then sees the same
      // load, and the ratio survives it.
      const long chunk = std::max(1L, N / 10);
      for (long rep = 0; rep < R; ++rep) {
        std::vector<double> total(runners.size(), 0.0);
        for (long lo = 0; lo < N; lo += chunk)
          for (size_t k = 0; k < runners.size(); ++k)
            total[k] += runners[k].pass(lo, std::min(N, lo + chunk));
        for (size_t k = 0; k < runners.size(); ++k)
          runners[k].ns.push_back(total[k] / static_cast<double>(N));
      }
      js << (first_fn ? "" : ",\n") << "    {\"name\": \"" << fn << "\", \"impls\": [\n";
      first_fn = false;
      for (size_t k = 0; k < runners.size(); ++k) {
        const Runner& r = runners[k];
        js << "      {\"name\": \"" << r.name << "\", \"ns\": " << json_list(r.ns);
        if (r.checked) {
          const size_t cap = 400;  // enough to read a mismatch, small enough for the JSON
          auto head = [cap](const std::vector<double>& v) {
            return std::vector<double>(v.begin(), v.begin() + static_cast<long>(std::min(cap, v.size())));
          };
          js << ", \"max_rel_err\": " << json_num(r.check.max_rel) << ", \"max_abs_err\": "
             << json_num(r.check.max_abs) << ", \"worst_state\": " << r.check.worst
             << ", \"worst_ours\": " << json_list(head(r.check.worst_ours))
             << ", \"worst_ref\": " << json_list(head(r.check.worst_ref));
        }
        js << "}" << (k + 1 < runners.size() ? ",\n" : "\n");
      }
      js << "    ]}";
    }
    js << "\n  ],\n  \"checksum\": " << json_num(g_sink) << "\n}\n";
    std::ofstream out(argv[2]);
    out << js.str();
    if (!out) throw std::runtime_error(std::string("cannot write ") + argv[2]);
  } catch (const std::exception& e) {
    std::cerr << "kb_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
