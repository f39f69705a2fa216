// An anti-roll bar (model.md section 1): a torsion bar between a car body and one truck
// frame that resists their relative roll and nothing else. Its links are vertical and
// pinned, so it carries no net vertical force (bounce passes freely) and no lateral force;
// what remains is a moment about x,
//   M = k_roll (roll_body - roll_truck) + c_roll (roll_body' - roll_truck'),
// equal and opposite on the two bodies. Residual rows (F_v = M v' + f_int - f_ext,
// system/component.h): +M on the body's roll row, -M on the truck's roll row; so a body
// rolled right of its truck is pulled back and the truck pulled along.
//
// The two roll DOFs are the bodies' rotations about x (body.h). With finite rotations
// the bar's moment acts about the truck's axle-parallel x axis; for the pitch and yaw of a
// car on its trucks (well under a degree) the difference from the roll DOFs' generalised
// force is second order, and this element keeps the first-order form.
//
// Units: k_roll [N m/rad] per bar (one per truck), c_roll [N m s/rad]; typical
// Shinkansen-type cars carry bars of order 1-3 MN m/rad per truck (parameters.md [E]).
#pragma once

#include "railquake/system/component.h"
#include "railquake/elements/body.h"

namespace railquake {

class AntiRollBar final : public Component {
 public:
  // Both bodies need a roll DOF, distinct; roll_stiffness, roll_damping >= 0 and finite,
  // not both zero. std::invalid_argument otherwise.
  AntiRollBar(const BodyDofs& body, const BodyDofs& truck, double roll_stiffness, double roll_damping = 0.0);
  std::string_view type_name() const override { return "anti_roll_bar"; }
  bool reads_dof_rates() const override { return false; }  // never reads q', v' (component.h)
  double roll_stiffness() const { return k_; }
  double roll_damping() const { return c_; }
  // The moment M on the body (the truck gets -M) at a local state.
  double moment(const LocalState& s) const;
  // Rows 0 (body roll) and 1 (truck roll) on the two rolls' q, and on their v when damped.
  std::vector<std::pair<int, int>> jacobian_structure() const override;

 protected:
  EvalStatus DoResidual(const LocalState& s, LocalVector r) const override;
  EvalStatus DoJacobian(const LocalState& s, double cj, LocalMatrix J) const override;

 private:
  double k_, c_;
};

}  // namespace railquake
