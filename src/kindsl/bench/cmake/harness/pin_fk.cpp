// Pinocchio's forward kinematics of every frame (see pin_algorithm.h).
#include <pinocchio/algorithm/frames.hpp>

#include "pin_algorithm.h"

static void frames_fk(const PinModel& model, PinData& data, const Eigen::VectorXd& q) {
  pinocchio::framesForwardKinematics(model, data, q);
}
KB_REGISTER(frames_fk, frames_fk);
