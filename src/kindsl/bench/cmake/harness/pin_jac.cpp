// Pinocchio's frame Jacobian, and the joint placements its check reads (see pin_algorithm.h).
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/kinematics.hpp>

#include "pin_algorithm.h"

static void fk(const PinModel& model, PinData& data, const Ref& q) {
  pinocchio::forwardKinematics(model, data, q);
}
KB_REGISTER(fk, fk);

static void frame_jacobian(const PinModel& model, PinData& data, const Eigen::VectorXd& q,
                           pinocchio::FrameIndex frame, PinData::Matrix6x& J) {
  pinocchio::computeFrameJacobian(model, data, q, frame, pinocchio::LOCAL_WORLD_ALIGNED, J);
}
KB_REGISTER(frame_jacobian, frame_jacobian);
