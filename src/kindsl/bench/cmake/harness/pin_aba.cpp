// Pinocchio's forward dynamics (see pin_algorithm.h).
#include <pinocchio/algorithm/aba.hpp>

#include "pin_algorithm.h"

// What pinocchio::aba(model, data, q, v, tau) runs (its default, Convention::LOCAL,
// picked at run time): called directly, so that the unused WORLD variant is not
// compiled too.
static void aba(const PinModel& model, PinData& data, const Ref& q, const Ref& v,
                const Ref& tau) {
  pinocchio::impl::abaLocalConvention(model, data, q, v, tau);
}
KB_REGISTER(aba, aba);
