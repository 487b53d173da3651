// Pinocchio's analytical derivatives of forward dynamics (see pin_algorithm.h): data.ddq,
// data.ddq_dq, data.ddq_dv and data.Minv (symmetric).
#include <pinocchio/algorithm/aba-derivatives.hpp>

#include "pin_algorithm.h"

static void aba_derivatives(const PinModel& model, PinData& data, const Ref& q, const Ref& v,
                            const Ref& tau) {
  pinocchio::computeABADerivatives(model, data, q, v, tau);
}
KB_REGISTER(aba_derivatives, aba_derivatives);
