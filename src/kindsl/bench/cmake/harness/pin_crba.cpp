// Pinocchio's joint-space inertia matrix (see pin_algorithm.h).
#include <pinocchio/algorithm/crba.hpp>

#include "pin_algorithm.h"

// What pinocchio::crba(model, data, q) runs (its default, Convention::LOCAL, picked at run
// time): called directly, so that the unused WORLD variant is not compiled too (a third
// of this file's compile time).
static void crba(const PinModel& model, PinData& data, const Ref& q) {
  pinocchio::impl::crbaLocalConvention(model, data, q);
}
KB_REGISTER(crba, crba);
