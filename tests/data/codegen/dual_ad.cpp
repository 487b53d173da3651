// A minimal forward-mode dual number: the generated C++ is a template on the scalar, so
// automatic differentiation types work. d tau / d q by duals = central differences.
#include <cmath>
#include <cstdio>
#include <Eigen/Core>

namespace dual {
struct Dual {
    double v, d;
    Dual(double x = 0.0, double dx = 0.0) : v(x), d(dx) {}
};
inline Dual operator+(Dual a, Dual b) { return {a.v + b.v, a.d + b.d}; }
inline Dual operator-(Dual a, Dual b) { return {a.v - b.v, a.d - b.d}; }
inline Dual operator-(Dual a) { return {-a.v, -a.d}; }
inline Dual operator*(Dual a, Dual b) { return {a.v * b.v, a.d * b.v + a.v * b.d}; }
inline Dual operator/(Dual a, Dual b) { return {a.v / b.v, (a.d * b.v - a.v * b.d) / (b.v * b.v)}; }
inline Dual sin(Dual a) { return {std::sin(a.v), std::cos(a.v) * a.d}; }
inline Dual cos(Dual a) { return {std::cos(a.v), -std::sin(a.v) * a.d}; }
inline Dual sqrt(Dual a) { double s = std::sqrt(a.v); return {s, a.d / (2.0 * s)}; }
}  // namespace dual

namespace Eigen {
template <> struct NumTraits<dual::Dual> : NumTraits<double> {
    typedef dual::Dual Real, NonInteger, Nested, Literal;
    enum { IsComplex = 0, IsInteger = 0, IsSigned = 1, RequireInitialization = 1,
           ReadCost = 2, AddCost = 2, MulCost = 4 };
};
}  // namespace Eigen

#define UR5_INSTANTIATE_HERE
#include "ur5_dynamics_impl.hpp"

int main()
{
    using dual::Dual;
    Eigen::Matrix<double, 6, 1> q, qd, qdd;
    Eigen::Matrix<double, 3, 1> g(0.0, 0.0, -9.81);
    for (int k = 0; k < 6; ++k) { q(k) = 0.3 * k - 0.7; qd(k) = 0.2 * k; qdd(k) = 0.5 - 0.1 * k; }
    int failures = 0;
    for (int j = 0; j < 6; ++j) {
        Eigen::Matrix<Dual, 6, 1> qa, qda, qdda, taua;
        Eigen::Matrix<Dual, 3, 1> ga;
        for (int k = 0; k < 6; ++k) { qa(k) = Dual(q(k), k == j ? 1.0 : 0.0); qda(k) = qd(k); qdda(k) = qdd(k); }
        for (int k = 0; k < 3; ++k) ga(k) = g(k);
        ur5::inverse_dynamics(qa, qda, qdda, ga, taua);
        const double h = 1e-6;
        Eigen::Matrix<double, 6, 1> qp = q, qm = q, tp, tm;
        qp(j) += h; qm(j) -= h;
        ur5::inverse_dynamics(qp, qd, qdd, g, tp);
        ur5::inverse_dynamics(qm, qd, qdd, g, tm);
        for (int k = 0; k < 6; ++k) {
            const double fd = (tp(k) - tm(k)) / (2 * h);
            if (std::fabs(fd - taua(k).d) > 1e-6 * (1.0 + std::fabs(fd))) {
                ++failures;
                std::printf("d tau[%d]/d q[%d]: dual %.12g, central difference %.12g\n", k, j, taua(k).d, fd);
            }
        }
    }
    std::printf("%s\n", failures ? "FAIL" : "ok");
    return failures ? 1 : 0;
}
