// Pinocchio's timed algorithms, compiled here from the wheel's headers.
//
// CMakeLists.txt compiles this file without PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION
// (which the pinocchio CMake target sets), so that the algorithms' templates are
// instantiated here, with -O3 -DNDEBUG like our code, instead of taken from
// libpinocchio_default.so, whose build flags are the wheel's. Measured on
// 2026-12-12: the library's crba was 9-43% slower than this build (hyq 865 vs
// 786 ns, chain-100 48804 vs 27833); rnea, aba and the kinematics within 2%.

#include "bench_pinocchio.h"

#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/rnea.hpp>

#ifdef PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION
#error "bench_pinocchio.cpp must instantiate Pinocchio's templates itself (see CMakeLists.txt)"
#endif

void kb_pin_rnea(const pinocchio::Model& model, pinocchio::Data& data, const Ref& q, const Ref& v,
                 const Ref& a) {
  pinocchio::rnea(model, data, q, v, a);
}

void kb_pin_crba(const pinocchio::Model& model, pinocchio::Data& data, const Ref& q) {
  pinocchio::crba(model, data, q);
}

void kb_pin_aba(const pinocchio::Model& model, pinocchio::Data& data, const Ref& q, const Ref& v,
                const Ref& tau) {
  pinocchio::aba(model, data, q, v, tau);
}

void kb_pin_frames_fk(const pinocchio::Model& model, pinocchio::Data& data,
                      const Eigen::VectorXd& q) {
  pinocchio::framesForwardKinematics(model, data, q);
}

void kb_pin_fk(const pinocchio::Model& model, pinocchio::Data& data, const Ref& q) {
  pinocchio::forwardKinematics(model, data, q);
}

void kb_pin_frame_jacobian(const pinocchio::Model& model, pinocchio::Data& data,
                           const Eigen::VectorXd& q, pinocchio::FrameIndex frame,
                           pinocchio::Data::Matrix6x& J) {
  pinocchio::computeFrameJacobian(model, data, q, frame, pinocchio::LOCAL_WORLD_ALIGNED, J);
}
