// Pinocchio's inverse dynamics (see pin_algorithm.h).
#include <pinocchio/algorithm/rnea.hpp>

#include "pin_algorithm.h"

static void rnea(const PinModel& model, PinData& data, const Ref& q, const Ref& v, const Ref& a) {
  pinocchio::rnea(model, data, q, v, a);
}
KB_REGISTER(rnea, rnea);
