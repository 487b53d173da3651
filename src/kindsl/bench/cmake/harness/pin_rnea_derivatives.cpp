// Pinocchio's analytical derivatives of inverse dynamics (see pin_algorithm.h): data.dtau_dq,
// data.dtau_dv and data.M (its upper triangle).
#include <pinocchio/algorithm/rnea-derivatives.hpp>

#include "pin_algorithm.h"

static void rnea_derivatives(const PinModel& model, PinData& data, const Ref& q, const Ref& v,
                             const Ref& a) {
  pinocchio::computeRNEADerivatives(model, data, q, v, a);
}
KB_REGISTER(rnea_derivatives, rnea_derivatives);
