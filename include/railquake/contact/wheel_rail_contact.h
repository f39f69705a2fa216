// Wheel/rail contact of one wheel (model.md section 2; paper Eq. 2-6), on the four DOFs of
// its wheelset (lateral y, vertical z, roll, yaw; the vehicle frame: x in the running
// direction, y to the left, z up, roll positive lifting the left side, yaw positive turning
// left). The wheel sits at lateral offset s*b (s = +1 left, -1 right) and r0 below the axle.
//
// Vertical (Eq. 2-3): compression  d = z_R - (z + s b roll) + dr(eta),  eta = s (y - y_R),
//   normal force N = ((d cos a) / G)^(3/2) along the contact normal (a the contact angle),
//   0 when d <= 0 (the wheel lifts off). Its components: vertical N cos a, lateral
//   -s N sin a (towards the track centre).
// Lateral (Eq. 4-6): flange contact when  dy = eta - u(h) >= 0, with the flange gap
//   u(h) = clearance + max(h, 0) / tan(flange angle) growing with the wheel rise h = -d,
//   while h < flange height (fading linearly to zero over the last flange_tip_rounding: the
//   tip is rounded): the rail's lateral (tilting) spring gives Q_f = k_p dy, the
//   lateral part of a normal force N_f = Q_f / sin(af) on the flange face (angle af), whose
//   vertical part Q_f cot(af) lifts the wheel, with Coulomb friction mu N_f opposing the
//   sliding along the face (regularised by tanh(w_t / flange_slip_speed)): this is what
//   makes a wheel climb when Q/P exceeds Nadal's limit (tan af - mu) / (1 + mu tan af). During
//   flange contact the lateral creep force is not applied ("only the flange pressure
//   acts", paper); the longitudinal creep (steering) is.
// Creep (Kalker's linear theory, coefficients scaled by (N / N_ref)^(2/3)), written with
//   slip velocities so that it holds at standstill too:
//   longitudinal  w_x = -V dr / r0 - s b yaw'
//   lateral       w_y = y' + r0 roll' - y_R' - V yaw
//   spin          w_sp = yaw' - s (V / r0) sin a
//   F_x = -f11 w_x / V_e,  F_y = -(f22 w_y + f23 w_sp) / V_e,  V_e = max(V, creep_speed_floor)
//   (below the floor the law is a regularised Coulomb friction: viscous, saturated at mu N),
//   saturated together by Shen-Hedrick-Elkins (1983):  F = eps(u) F_lin, u = |F_lin|/(mu N),
//   eps = 1 - u/3 + u^2/27 for u <= 3, 1/u beyond (C1 at u = 3). The spin moment is neglected.
// Generalised forces on (y, z, roll, yaw) from the force (F_x, F_y, F_z) at the contact point
//   r = (0, s b, -r0):  Q = (F_y, F_z, s b F_z + r0 F_y, -s b F_x).
// Root functions (signed): d cos a (lift-off / landing), dy (flange contact on / off),
//   flange height - h (the flange tip passes the rail head).
// The Jacobian is forward-mode automatic differentiation (ceres::Jet) of the same law.
#pragma once

#include <array>
#include <memory>
#include <string>

#include "railquake/contact/contact_geometry.h"
#include "railquake/system/component.h"
#include "railquake/track/rail_input.h"

namespace railquake {

struct WheelRailParameters {
  double nominal_radius = 0.43;           // r0 [m] [S]
  double contact_half_distance = 0.745;   // b [m] [S]
  double hertz_G = 4.42e-8;               // d = G P^(2/3) [m/N^(2/3)] [D]
  double reference_load = 56.4e3;         // N at which f11, f22, f23 are given [N] [D]
  double f11 = 10.7e6, f22 = 9.0e6;       // [N] [D] Kalker
  double f23 = 19.1e3;                    // [N m] [D] Kalker
  double friction = 0.3;                  // mu [E]
  double creep_speed_floor = 1.0;         // V_e floor [m/s] [E] regularisation at standstill
  double flange_clearance = 0.006;        // lateral play to flange contact [m] [E]
  double flange_angle = 1.1344640137963142;  // 65 deg [E]
  double flange_height = 0.030;           // [m] [P]
  double rail_lateral_stiffness = 3.0e7;  // k_p per wheel [N/m] [E] (~ one fastener's share)
  double max_compression = 0.005;         // beyond: non-physical, recoverable [m]
  double flange_slip_speed = 0.01;        // tanh regularisation of flange friction [m/s] [E]
  double flange_tip_rounding = 0.005;     // flange force fades to 0 over the last 5 mm [m] [E]
  std::shared_ptr<const ContactGeometry> geometry = make_conical_tread(1.0 / 40.0);  // [S]

  bool IsValid(std::string* error) const;
};

// The DOFs of one wheelset: lateral, vertical, roll, yaw.
struct WheelsetDofs {
  DofId y = -1, z = -1, roll = -1, yaw = -1;
};

// The wheel's running: x(t) = x0 + heading * speed * t along the line; heading -1 runs in -x
// (then the vehicle's left is the line's right).
struct WheelPath {
  double x0 = 0.0;
  double speed = 0.0;  // >= 0 [m/s]
  int heading = 1;     // +1 or -1
};

// Everything the contact computes, for outputs and criteria.
struct WheelRailState {
  double x = 0.0;                    // line position
  double lateral_displacement = 0.0; // y - y_R (vehicle frame) [m]: derailment at > 70 mm
  double eta = 0.0;                  // towards the flange [m]
  double rise = 0.0;                 // h = -d [m] (negative while in contact)
  double normal_force = 0.0;         // N [N]
  double vertical_force = 0.0;       // P: tread N cos a + flange lift [N], on the wheel
  double lateral_force = 0.0;        // total on the wheel along y (tread, creep, flange) [N]
  double lateral_force_outward = 0.0;  // s * lateral_force: > 0 pushes the wheel outwards
  double creep_longitudinal = 0.0, creep_lateral = 0.0;  // saturated creep forces [N]
  double flange_force = 0.0;         // k_p dy >= 0 [N]
  double saturation = 0.0;           // u = |F_lin| / (mu N)
  double normal_compression = 0.0;   // d cos a [m]: > 0 in contact (root function 0)
  double flange_overlap = 0.0;       // dy = eta - u(h) [m]: >= 0 at the flange (root 1)
  bool in_contact = false, flange_contact = false;
  // Derailment quotient Q / P: Q the lateral force the wheel puts on its rail, positive
  // outwards (the rail pushed away from the track centre, as by a climbing flange), P the
  // vertical force; 0 when P <= min_vertical_force (a wheel landing or lifting carries P -> 0
  // and Q/P would be meaningless).
  double derailment_quotient(double min_vertical_force = 0.0) const;
};

class WheelRailContact final : public Component {
 public:
  WheelRailContact(WheelsetDofs wheelset, int side, WheelPath path, WheelRailParameters params,
                   std::shared_ptr<const RailInput> rails);
  std::string_view type_name() const override { return "wheel_rail_contact"; }
  int side() const { return side_; }
  const WheelPath& path() const { return path_; }
  const WheelRailParameters& parameters() const { return p_; }

  int num_roots() const override { return 3; }
  void roots(const LocalState& s, std::span<double> g) const override;

  WheelRailState state(const LocalState& s) const;

 protected:
  EvalStatus DoResidual(const LocalState& s, LocalVector r) const override;
  EvalStatus DoJacobian(const LocalState& s, double cj, LocalMatrix J) const override;

 private:
  template <class T>
  EvalStatus evaluate(double t, const std::array<T, 4>& q, const std::array<T, 4>& v,
                      std::array<T, 4>& generalised, WheelRailState* out) const;
  RailPointMotion rail(double t) const;

  int side_;
  WheelPath path_;
  WheelRailParameters p_;
  std::shared_ptr<const RailInput> rails_;
};

}  // namespace railquake
