// Wheel/rail contact of one wheel (model.md section 2; paper Eq. 2-6), on the four DOFs of
// its wheelset (lateral y, vertical z, roll, yaw; the vehicle frame: x in the running
// direction, y to the left, z up, roll positive lifting the left side, yaw positive turning
// left). The wheel sits at lateral offset s*b (s = +1 left, -1 right) and r0 below the axle.
//
// The contact point. The wheel's nominal contact point r = (0, s b, -r0) turns with the
// wheelset's exact roll phi (the lowest point of the rolling circle; yaw's share is second
// order and left out):
//   y_c = y + s b (cos phi - 1) + r0 sin phi,   z_c = z + s b sin phi + r0 (1 - cos phi),
// so the contact point moves laterally by about r0 phi (27.5 mm at 0.064 rad). eta, the
// rise, the flange overlap, the lateral displacement (the derailment criterion) and the
// post-derailment switch all use this one point.
// Vertical (Eq. 2-3): compression  d = z_R - z_c + dr(eta),  eta = s (y_c - y_R),
//   normal force N = ((d cos a) / G)^(3/2) along the contact normal (a the contact angle),
//   0 when d <= 0 (the wheel lifts off). Its components: vertical N cos a, lateral
//   -s N sin a (towards the track centre).
// Lateral (Eq. 4-6): the flange against the rail head, from the flange face over the flange
//   tip to the rail head's field edge, as one penalty contact in the plane of the wheel's
//   lateral and vertical position relative to the rail (eta, h), h = -d the rise. The
//   flange/rail-head overlap region there is bounded by three features, with penetrations
//     face: pen_f = dy sin(af),  dy = eta - u(h),  u(h) = clearance + max(h, 0) / tan(af)
//           (the flange gap of Eq. 4-6, growing as the wheel climbs; af the flange angle)
//     tip:  pen_t = flange_height - h          (the flange tip below the rail's crown)
//     edge: pen_e = eta_tip + rail_head_width - eta   (the tip still over the rail head;
//           eta_tip = u(flange_height) is where the tip passes the gauge corner)
//   and the penetration is their C1 smooth minimum pen over a blend width
//   flange_tip_rounding (the rounded tip: the contact normal turns from the face to the
//   crown without a jump). The normal force is k pen along minus the gradient of pen,
//   k = k_p / sin^2(af), so that on the face it is exactly the rail's lateral (tilting)
//   spring Q_f = k_p dy of Eq. 6, with the vertical part Q_f cot(af) that lifts a climbing
//   wheel; on the tip it holds the wheel up by the crown; past the field edge it lets it
//   fall outside. A wheel whose tip is over the rail head is therefore never pushed back
//   inwards by a flange spring, and the force goes to zero continuously as the tip passes
//   the gauge corner (pen_t -> 0) or the field edge (pen_e -> 0). Coulomb friction
//   mu N_f opposes the sliding along the contact tangent (regularised by
//   tanh(w_t / flange_slip_speed)): on the face this is what makes a wheel climb when Q/P
//   exceeds Nadal's limit (tan af - mu) / (1 + mu tan af). During flange contact the
//   lateral creep force is not applied ("only the flange pressure acts", paper); the
//   longitudinal creep (steering) is. The withdrawal is smoothed over the first
//   flange_creep_fade (0.5 mm, where Q_f is 15 kN) of lateral overlap, C1, and follows the
//   flange force back to zero at the tip: a jump there made Newton fail at every step while
//   a wheel rode lightly on its flange (the step size fell to 1e-8 s in a 900 gal run).
//   (The rise's own dependence on eta through dr(eta), a slope of gamma = 1/40, is left out
//   of the flange force's direction.)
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
// Root functions (signed): d cos a (lift-off / landing), pen (flange contact on / off),
//   flange height - h (the flange tip passes the rail head).
// The Jacobian is forward-mode automatic differentiation (ceres::Jet) of the same law.
//
// On a RailTrack (the second constructor): the rail point is the prescribed part (the rail
// input: irregularity, rigid motion; a PrescribedRails with nothing for none) plus the rail
// beam's deflection under the wheel, in line coordinates
//   y_R = prescribed + sum n_k q_k (lateral element),  z_R = prescribed + sum n_k q_k (vertical),
//   rates: prescribed + sum n_k v_k + (dx/dt) sum dn_k q_k (the material rate at the moving
//   point), the lateral part times heading into the vehicle frame as for the prescribed rails.
// The local DOFs are then [y, z, roll, yaw, the 4 DOFs of the lateral rail element at x, the
// 4 of the vertical one]. The wheel exerts on the rail -Q_y (vehicle frame), i.e.
// -heading Q_y along the line's y, and -Q_z vertically; a rail row k gets minus n_k times
// that (residual = internal - applied): +heading n_k Q_y, +n_k Q_z, so that action =
// -reaction (a rigid translation of wheel and rail does no work). The elements are chosen at
// construction (x at t = 0) and changed only in accept_step / reset_to_time (set_dofs) when
// x(t) has left them; between accepts the shape functions of the current element are used
// even slightly outside it (Hermite extrapolation, a cubic: harmless for the fraction of an
// element a step covers).
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <string>

#include "railquake/contact/contact_geometry.h"
#include "railquake/system/component.h"
#include "railquake/system/state_memo.h"
#include "railquake/track/rail_input.h"
#include "railquake/track/deck_rails.h"
#include "railquake/track/rail_track.h"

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
  double flange_tip_rounding = 0.002;     // blend width of the flange features (tip rounding) [m] [E]
  double rail_head_width = 0.065;         // 60 kg rail (JIS E 1101) head width [m] [S]
  double flange_creep_fade = 0.0005;      // lateral creep withdrawn over this overlap [m] [E]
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
  double t0 = 0.0;     // x(t) = x0 + heading * speed * (t - t0): x0 is where the wheel is at t0
  double x(double t) const { return x0 + heading * speed * (t - t0); }
};

// Everything the contact computes, for outputs and criteria.
struct WheelRailState {
  double x = 0.0;                    // line position
  double lateral_displacement = 0.0; // y_c - y_R of the contact point (vehicle frame) [m]: derailment at > 70 mm
  double eta = 0.0;                  // towards the flange [m]
  double rise = 0.0;                 // h = -d [m] (negative while in contact)
  double normal_force = 0.0;         // N [N]
  double vertical_force = 0.0;       // P: tread N cos a + flange lift [N], on the wheel
  double lateral_force = 0.0;        // total on the wheel along y (tread, creep, flange) [N]
  double lateral_force_outward = 0.0;  // s * lateral_force: > 0 pushes the wheel outwards
  double creep_longitudinal = 0.0, creep_lateral = 0.0;  // saturated creep forces [N]
  double flange_force = 0.0;         // lateral part of the flange normal force, towards the track centre on the wheel [N] (k_p dy on the face)
  double flange_normal_force = 0.0;  // N_f = k pen [N]
  double flange_penetration = 0.0;   // pen (smooth minimum of the features) [m]: > 0 in flange contact (root 1)
  double tip_on_crown_share = 0.0;   // weight of the tip feature in pen: 1 = the flange tip rides on the crown
  double saturation = 0.0;           // u = |F_lin| / (mu N)
  double normal_compression = 0.0;   // d cos a [m]: > 0 in contact (root function 0)
  double flange_overlap = 0.0;       // dy = eta - u(h): lateral overlap at the flange face [m]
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
  // On the rail of `track` under this wheel (the line's left rail, index 0, when side *
  // heading > 0, else the right, 1), plus the prescribed `rails`. The track must outlive the
  // contact. std::invalid_argument when track is null or a rail DOF is held (< 0);
  // std::out_of_range when x(0) is off the track.
  WheelRailContact(WheelsetDofs wheelset, int side, WheelPath path, WheelRailParameters params,
                   std::shared_ptr<const RailInput> rails, const RailTrack* track);
  // On rails that follow the structure's deck laterally (track/deck_rails.h: the cheaper
  // rail model), plus the prescribed `rails`. The local DOFs are [y, z, roll, yaw, the
  // current deck piece's structure DOFs]; the wheel's lateral force goes to them as
  // +heading n_k Q_y (the same sign rule as the rail rows above); vertically the rails are
  // rigid. The piece changes only in accept_step / reset_to_time. `deck` must outlive this;
  // std::invalid_argument when null, std::out_of_range when x(0) is off the deck.
  WheelRailContact(WheelsetDofs wheelset, int side, WheelPath path, WheelRailParameters params,
                   std::shared_ptr<const RailInput> rails, const DeckRails* deck);
  std::string_view type_name() const override { return "wheel_rail_contact"; }
  bool reads_dof_rates() const override { return false; }  // never reads q', v' (component.h)
  int side() const { return side_; }
  const WheelPath& path() const { return path_; }
  const WheelRailParameters& parameters() const { return p_; }

  int num_roots() const override { return 3; }
  void roots(const LocalState& s, std::span<double> g) const override;

  // The contact's state at s. Asked for the same s again (the derailment monitor and
  // accept_step both ask for each accepted step's, and the root functions where events are
  // located), the last answer is handed back (system/state_memo.h): the same numbers, one
  // evaluation.
  WheelRailState state(const LocalState& s) const;
  const RailTrack* track() const { return track_; }
  int track_rail() const { return track_rail_; }  // 0 left, 1 right (line); -1 without track
  int lateral_element() const { return lat_.element; }
  int vertical_element() const { return vert_.element; }

  // ---- The switch to the post-derailment model (model.md section 3) ----------------------
  // Off by default (the contact then never switches: the shake-table studies). When
  // enabled, an accepted step switches the wheel for good (no re-railing is modelled) when
  //   outwards: its rise h >= flange_height and eta >= flange_clearance + flange_height /
  //             tan(flange angle) (the flange tip is over the rail's gauge corner: it has
  //             passed over the rail head), or
  //   inwards:  eta <= inward_eta (the rail head has left the tread on the gauge side: the
  //             wheel falls inside the track),
  // calls on_derail(t) (which activates the post-derailment contact) and requests an
  // integrator restart. From then on this contact's residual and Jacobian are zero (the
  // pattern is kept); state() still reports the kinematics (lateral displacement, rise).
  struct DerailSwitch {
    bool enabled = false;
    // -(the tread's extent outside the nominal contact point + half the rail head):
    // -(e_out + rail_half_width) = -(0.060 + 0.0325) m for the default outline of
    // contact/post_derailment.h (wheel width 125 mm, back face 65 mm inside the contact point).
    double inward_eta = -0.0925;
    std::function<void(double t)> on_derail;
  };
  void set_derail_switch(DerailSwitch sw) {
    switch_ = std::move(sw);
    memo_.clear();
  }
  bool derailed() const { return derailed_; }
  double derailed_at() const { return derailed_at_; }

  bool keeps_step_history() const override { return true; }
  void accept_step(const LocalState& s) override;
  void reset_to_time(double t) override;
  // On deck rails, the DOFs of the next kDeckPiecesAhead pieces (the next two blocks): the
  // pattern then holds a wheel's next couplings before it gets there (Component::
  // anticipated_dofs). Measured on the coupled sub case (benchmarks/README.md, "Speed toward
  // the limit"): 704 pattern rebuilds in 10 s without it.
  static constexpr int kDeckPiecesAhead = 4;
  // On rail beams, the DOFs of the next kTrackElementsAhead rail elements (2.5 m on the
  // default 0.625 m spacing): a pattern rebuild every fourth node instead of every node.
  static constexpr int kTrackElementsAhead = 4;
  void anticipated_dofs(std::vector<DofId>& out) const override;

 protected:
  EvalStatus DoResidual(const LocalState& s, LocalVector r) const override;
  EvalStatus DoJacobian(const LocalState& s, double cj, LocalMatrix J) const override;

 private:
  // q, v: num_dofs() entries each (4, or 12 on a track).
  template <class T>
  EvalStatus evaluate(double t, const T* q, const T* v, std::array<T, 4>& generalised,
                      WheelRailState* out) const;
  template <int N>
  EvalStatus jacobian_n(const LocalState& s, LocalMatrix J) const;
  RailPointMotion rail(double t) const;
  double x_at(double t) const { return path_.x(t); }
  // The rail element (lateral or vertical) under the wheel: its DOFs, start and length.
  struct RailElement {
    int element = -1;
    std::array<DofId, 4> dofs{-1, -1, -1, -1};
    double x_left = 0.0, length = 0.0;
    // A moving window's node offsets (RailTrack::RailSample::offset_*), zero otherwise.
    std::array<double, 4> offset_a{}, offset_b{}, offset_t{};
    bool offset = false;
  };
  RailElement find_element(TrackDirection d, double x) const;
  bool update_elements(double t);  // true if the DOFs changed (set_dofs called)
  void update_deck(double t);

  int side_;
  WheelPath path_;
  WheelRailParameters p_;
  double inv_reference_load_23_;  // N_ref^(-2/3): the creep scaling (N / N_ref)^(2/3)
  std::shared_ptr<const RailInput> rails_;
  const RailTrack* track_ = nullptr;
  int track_rail_ = -1;
  RailElement lat_, vert_;
  DeckFollower deck_;
  DerailSwitch switch_;
  bool derailed_ = false;
  double derailed_at_ = -1.0;
  static constexpr int kMaxLocal = 12;  // 4 wheelset DOFs + 8 of two rail elements or of a deck piece (kMaxTerms)
  mutable LocalStateMemo<WheelRailState, kMaxLocal> memo_;  // the last state(); cleared by every non-const method
};

}  // namespace railquake
