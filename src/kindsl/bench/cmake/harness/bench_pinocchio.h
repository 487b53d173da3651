// Pinocchio's timed algorithms behind plain function pointers, one translation unit each
// (pin_<function>.cpp, compiled from the wheel's headers with the benchmark's own flags;
// see pin_algorithm.h).
//
// Only the files of the functions a run times are compiled (CMake's KB_FUNCTIONS): each
// is tens of seconds of compiling. A linked file fills its entries when the program
// starts; a null entry is a function this build left out. The calls go through a
// pointer, as ours do (kb_api.h).
#pragma once

#include <pinocchio/multibody/data.hpp>
#include <pinocchio/multibody/model.hpp>

#include <Eigen/Core>

using Ref = Eigen::Ref<const Eigen::VectorXd>;
using PinModel = pinocchio::Model;
using PinData = pinocchio::Data;

struct kb_pin_algorithms {
  void (*rnea)(const PinModel&, PinData&, const Ref& q, const Ref& v, const Ref& a);
  void (*crba)(const PinModel&, PinData&, const Ref& q);
  void (*aba)(const PinModel&, PinData&, const Ref& q, const Ref& v, const Ref& tau);
  void (*frames_fk)(const PinModel&, PinData&, const Eigen::VectorXd& q);
  // jac: the joint placements (for the base rotation), then the frame's Jacobian
  void (*fk)(const PinModel&, PinData&, const Ref& q);
  void (*frame_jacobian)(const PinModel&, PinData&, const Eigen::VectorXd& q,
                         pinocchio::FrameIndex frame, PinData::Matrix6x& J);
  // the analytical derivatives: computeRNEADerivatives, computeABADerivatives (into data)
  void (*rnea_derivatives)(const PinModel&, PinData&, const Ref& q, const Ref& v,
                           const Ref& a);
  void (*aba_derivatives)(const PinModel&, PinData&, const Ref& q, const Ref& v,
                          const Ref& tau);
};

// Zero-initialised before any file's start-up code runs (bench_main.cpp defines it).
extern kb_pin_algorithms kb_pin;
