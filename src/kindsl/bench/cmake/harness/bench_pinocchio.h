// Pinocchio's timed algorithms behind plain functions (bench_pinocchio.cpp).
//
// That file compiles them from the wheel's headers with the benchmark's own
// flags, so that both sides of the comparison are compiled alike; the calls
// cross object files, as ours do.
#pragma once

#include <pinocchio/multibody/data.hpp>
#include <pinocchio/multibody/model.hpp>

#include <Eigen/Core>

using Ref = Eigen::Ref<const Eigen::VectorXd>;

void kb_pin_rnea(const pinocchio::Model& model, pinocchio::Data& data, const Ref& q, const Ref& v,
                 const Ref& a);
void kb_pin_crba(const pinocchio::Model& model, pinocchio::Data& data, const Ref& q);
void kb_pin_aba(const pinocchio::Model& model, pinocchio::Data& data, const Ref& q, const Ref& v,
                const Ref& tau);
void kb_pin_frames_fk(const pinocchio::Model& model, pinocchio::Data& data,
                      const Eigen::VectorXd& q);
void kb_pin_fk(const pinocchio::Model& model, pinocchio::Data& data, const Ref& q);
void kb_pin_frame_jacobian(const pinocchio::Model& model, pinocchio::Data& data,
                           const Eigen::VectorXd& q, pinocchio::FrameIndex frame,
                           pinocchio::Data::Matrix6x& J);
