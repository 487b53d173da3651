// Included by every pin_<function>.cpp: one of Pinocchio's timed algorithms, compiled here.
//
// CMakeLists.txt compiles these files without PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION
// (which the pinocchio CMake target sets), so that the algorithms' templates are
// instantiated here, with -O3 -DNDEBUG like our code, instead of taken from
// libpinocchio_default.so, whose build flags are the wheel's. Measured on
// 2026-12-12: the library's crba was 9-43% slower than this build (hyq 865 vs
// 786 ns, chain-100 48804 vs 27833); rnea, aba and the kinematics within 2%.
#pragma once

#include "bench_pinocchio.h"

#ifdef PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION
#error "pin_*.cpp must instantiate Pinocchio's templates themselves (see CMakeLists.txt)"
#endif

// KB_REGISTER(field, function): fills kb_pin.field when the program starts.
#define KB_REGISTER(field, fn) \
  static const bool kb_registered_##field = (kb_pin.field = &fn, true)
