// The foundation of one structure block (model.md section 5): the block is a rigid body on
// a horizontal and a yawing non-linear spring at its centre of gravity, each in parallel with
// a viscous damper, acting between the block and its own (delayed) ground motion. Absolute
// coordinates: the springs see y_block - y_ground(t) and the dampers the relative velocity,
// so each block may have its own input (multi-support excitation, wave passage).
//
// Lateral:  F = F_h(y - y_g) + c (y' - y_g'),   F_h tri-linear (structure/trilinear.h) or
//           linear with the secant stiffness at yield Ky = m (2 pi / Teq)^2.
// Yaw:      M = r F_h,psi(r psi) + c_psi psi',  the same law in the displacement r psi of the
//           columns at radius r from the centre (r^2 = the mean square of the column rows'
//           distances: 80 m^2 for the four rows of a three-span 24 m block at +-4, +-12 m),
//           with its own history; the ground does not yaw.
// Damping:  5 % of critical at the initial stiffness: c = 2 zeta sqrt(K1 m), c_psi =
//           2 zeta sqrt(r^2 K1 J) (initial-stiffness proportional, constant in time: it does
//           not fall as the block yields; stated, as model.md asks).
// The laws' histories move only in accept_step (after an accepted step).
#pragma once

#include <memory>
#include <string>

#include "railquake/structure/trilinear.h"
#include "railquake/system/component.h"

namespace railquake {

class TimeFunction;

enum class SupportLaw { trilinear, linear };

struct BlockSupportParameters {
  double mass = 0.0;          // kg, of the block with its share of the girders
  double yaw_inertia = 0.0;   // kg m^2
  TrilinearSkeleton skeleton; // lateral; the yaw law uses the same in r psi
  SupportLaw law = SupportLaw::trilinear;
  double unloading_exponent = 0.4;
  double yaw_radius = 0.0;    // m, r; 0 = no yaw spring (the yaw DOF then needs no support)
  double damping_ratio = 0.05;
  bool IsValid(std::string* error) const;
  // The stiffness the dampers and the linear law use: K1 (trilinear) or Ky (linear).
  double initial_stiffness() const;
};

class BlockSupport final : public Component {
 public:
  // lateral, yaw: the block's DOFs (yaw may be -1: lateral only). ground: the ground's
  // lateral displacement with its velocity as rate (null = fixed ground).
  BlockSupport(DofId lateral, DofId yaw, const BlockSupportParameters& p,
               std::shared_ptr<const TimeFunction> ground);
  std::string_view type_name() const override { return "block_support"; }
  bool reads_dof_rates() const override { return false; }  // never reads q', v' (component.h)
  std::vector<std::pair<int, int>> jacobian_structure() const override;
  bool keeps_step_history() const override { return true; }
  void accept_step(const LocalState& s) override;
  void reset_history();
  // Takes over another support's committed history (tri-linear states, extremes): a run that
  // continues where a run of the same block stopped. std::invalid_argument when the two
  // differ in parameters (initial stiffness, yield, yaw).
  void copy_history(const BlockSupport& from);

  const BlockSupportParameters& parameters() const { return p_; }
  double lateral_damping() const { return c_; }
  double yaw_damping() const { return c_yaw_; }
  // Relative lateral displacement y - y_g at t from a local state.
  double relative_displacement(const LocalState& s) const;
  const TrilinearHysteresis& lateral_law() const { return lateral_; }
  const TrilinearHysteresis& yaw_law() const { return yaw_; }
  // Extremes over the accepted steps.
  double max_relative_displacement() const { return max_rel_; }
  double max_yaw() const { return max_yaw_; }

 private:
  EvalStatus DoResidual(const LocalState& s, LocalVector r) const override;
  EvalStatus DoJacobian(const LocalState& s, double cj, LocalMatrix J) const override;
  TrilinearHysteresis::Response lateral_force(double d) const;
  TrilinearHysteresis::Response yaw_force(double d) const;

  BlockSupportParameters p_;
  std::shared_ptr<const TimeFunction> ground_;
  bool has_yaw_;
  double c_ = 0.0, c_yaw_ = 0.0;
  TrilinearHysteresis lateral_, yaw_;
  double max_rel_ = 0.0, max_yaw_ = 0.0;
};

}  // namespace railquake
