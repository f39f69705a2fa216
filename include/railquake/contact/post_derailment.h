// Post-derailment contact of one wheel (model.md section 3, paper Fig. 4): once a wheel has
// derailed (its flange tip has passed over the rail head) it leaves the Hertz/creep
// WheelRailContact and is handled by this one: the wheel's cross-section is a piecewise
// straight outline, the rail a box, the track surface a height profile along x, the guide
// device a box beside the rail, and every pair is a penalty contact.
//
// DOFs and frames are those of WheelRailContact: the wheelset's (y, z, roll, yaw) in the
// vehicle frame (x running direction, y left, z up, roll positive lifting the left side);
// the wheel at side s = +1 (left) / -1 (right) sits at lateral s b and r0 below the axle.
//
// Local frame of one wheel (the "rail frame"): e lateral, positive outwards (towards this
// wheel's field side, the direction in which it derails over its rail), h up, origin at the
// rail head's centre and top (rail input + deck). In it the wheel's nominal contact point
// (tread at radius r0, at lateral s b) sits at (0, 0) when y = y_R, z = z_R, roll = 0.
//   eta  = s (y - y_R)                 outward displacement of the axle relative to its rail
//   rise = z + s b sin(roll) + r0 (1 - cos(roll)) - z_R   height of the rolled contact
//                                      point above its on-rail position
// A point of the outline at nominal (e_i, h_i) (offset r = (s (b + e_i), -r0 + h_i) from
// the axle) moves with the wheelset's exact roll, as the running contact's contact point
// (wheel_rail_contact.h), so that the two contacts see one wheel at the switch:
//   (dy, dz) = R(roll) r - r,   e = e_i + eta + s dy,   h = h_i + z - z_R + dz
// (to first order e_i + eta + s roll (r0 - h_i) and h_i + z + s b roll - z_R + s roll e_i).
//
// The wheel outline (nominal, before the motion), two convex pieces (the whole outline is
// not convex: the flange root is a re-entrant corner):
//   tread piece : (e_root, h_root) - (e_out, h_out) - (e_out, H) - (e_root, H)
//                 the 1/40 cone h = gradient e from the flange root to the outer face,
//                 a vertical outer face, a top at H = outline_height above the tread;
//   flange piece: (e_back, h_tip) - (e_tip, h_tip) - (e_root, h_root) - (e_root, H) - (e_back, H)
//                 a trapezoid below the tread at its root, its face at flange_angle (65 deg,
//                 as WheelRailParameters) from the horizontal, a flat tip, a vertical back face;
//   e_root = -(rail_head_width / 2 + flange_clearance) (the flange face is flange_clearance
//   from the rail's gauge corner at eta = 0, as in WheelRailContact), h_root = gradient e_root,
//   h_tip = -flange_height, e_tip = e_root - (h_root - h_tip) / tan(flange_angle),
//   e_back = -flange_back_offset, e_out = wheel_width - flange_back_offset.
//   The tip is flange_height below the nominal contact point (the tread at the rail centre),
//   the reference of WheelRailContact's rise: its derailment switch (rise h >= flange_height
//   with the tip over the rail's gauge corner) then hands over a wheel whose flange tip is
//   gradient eta >= 0.5 mm above the rail top, not inside the rail (measured from the root,
//   the flange would be 29.0 mm deep for the defaults). The tread leaves the rail head on
//   the gauge side at eta = -(e_out + rail_head_width / 2) = -92.5 mm for the defaults.
// The section is the one through the axle: for the rail and the guide (long along x) the
// deepest one; for the sleepers the disc shape along x is added (below).
//
// Obstacles (boxes [e0, e1] x [h0, h1] in the rail frame; they all move with the rail
// laterally and vertically):
//   rail   : [-w/2, w/2] x [-surface_depth, 0]  (w = rail_head_width, top = rail top)
//   surface: the half-space h <= -surface_depth (flat: slab, ladder), or, with sleepers, a
//            profile along x: sleeper tops [c_k - ws/2, c_k + ws/2] (c_k = first_sleeper_x +
//            k spacing) at -surface_depth, the crib ballast between them ballast_depth lower.
//            Over a surface interval [xa, xb] the wheel disc (in the x-z plane) reaches down
//            to R - sqrt(R^2 - dx^2) less deep, dx = distance from the wheel's x to [xa, xb],
//            R = the radius of the piece's lowest point (r0 + flange depth for the flange):
//            the interval's top is lowered by that sag, and the penetration rate gains
//            -d(sag)/dt (the impact of a rolling wheel on a sleeper edge). Each interval
//            within R of the wheel is a contact of its own (a wheel may touch two sleepers
//            at once); the force on a sleeper edge is taken vertical (no x DOF).
//   guide  : external: [w/2 + external_guide_gap, ... + guide_width], on the field side;
//            internal: [-(w/2 + internal_guide_gap + guide_width), -(w/2 + internal_guide_gap)],
//            on the gauge side (it catches this wheel moving inwards, i.e. its partner derailing
//            outwards); h from -surface_depth to -surface_depth + guide_height.
//
// Penalty contact of a convex piece P and a box B (all pairs summed):
//   vertical depth  dv = h1 - min{h : (e, h) in P, e0 <= e <= e1}   (lift P clear of the box)
//   lateral depths  dl+ = e1 - min{e : (e, h) in P, h0 <= h <= h1}   (push P outwards, +e)
//                   dl- = max{e : (e, h) in P, h0 <= h <= h1} - e0   (push P inwards, -e)
//   (exact for a convex P: the extremes are at vertices or edge crossings of the strip).
//   In contact when dv > 0, dl+ > 0, dl- > 0. The push is along the box axis of the smaller
//   depth (the minimal translation along the box's axes), dl = min(dl+, dl-), blended over
//   corner_blend so that the force direction turns smoothly at a box corner:
//     w_v = (1 + tanh((dl - dv) / corner_blend)) / 2,  w_l = 1 - w_v   (corner_blend 0: a switch)
//   vertical part: N_v = w_v max(0, k_v dv + c_v f(dv) dv'), along +h, acting at
//     (the middle of the e-range of P below h1, clipped to [e0, e1]; h1);
//     Coulomb friction -mu N_v tanh(u_e / slip_speed) along e, u_e the lateral sliding
//     speed of the wheel point there relative to the box, with the rolling term -V yaw
//     (a yawed wheel rolls sideways: u_e = s (y' - roll' dz - y_R' - V yaw), as
//     WheelRailContact's lateral creepage);
//   lateral part: N_l = w_l max(0, k_l dl + c_l f(dl) dl'), along +-e, acting at
//     (e1 or e0; the middle of the h-range of P beyond that face, clipped to [h0, h1]);
//     friction -mu N_l tanh(u_h / slip_speed) along h.
//   The depth rates are the normal relative velocities of the wheel's material point at the
//   contact point (the clipped-edge slope terms of the exact rate are left out: the damper is
//   a dissipation model), and do not include the spin (a body of revolution's shape does not
//   move when it spins). Damping: c = 2 damping_ratio sqrt(k damping_mass) per contact
//   (damping_mass = one wheel's share of a 2 t wheelset), grown in over the first
//   damping_onset_depth of depth, f(d) = tanh(d / damping_onset_depth) (f = 1 when 0: plain
//   Kelvin-Voigt), so that the force is continuous at first touch. Linear springs throughout.
// Limits of this choice: the push is along the box axes only (not along the slanted flange
// face: a 65 deg face on the rail's corner is pushed sideways and does not climb; climbing
// before derailment is WheelRailContact's); a box is a box (no rounded rail head, no rail
// web/foot: the rail box reaches down to the surface); penetrations are measured in the
// section through the axle (plus the disc sag over sleepers), no longitudinal force and no
// spin DOF (the wheel is assumed to roll without longitudinal slip at whatever touches), so
// the yaw row gets nothing; the surface, guide and rail all move with the rail input at the
// wheel's x (its irregularity included: millimetres next to these depths) and the deck.
// The lateral push keeps the side it took when the pair first touched (the side of the
// smaller lateral depth then), until the pair separates: without that memory, a flange
// driven into the rail box from the field side past the box's middle (at 56 mm for the
// defaults) would be pushed on through to the gauge side, the force flipping from +k dl to
// -k dl at once; a wheel cannot pass through a rail. The side changes only in accept_step
// (reset_to_time forgets it). Measured: the full fragility study's failed runs were wheels
// swung back against the field face of their rail after they had dropped beside it.
// A depth beyond max_penetration is non-physical: EvalStatus::recoverable (the step is cut).
//
// Generalised forces from a force (F_y, F_z) = (s F_e, F_h) at the contact point, offset
// (dy, dz) from the axle centre: Q = (F_y, F_z, dy F_z - dz F_y, 0); residual rows -Q.
//
// On a deck (DeckRails: the rails follow the structure's deck laterally, vertically rigid):
// y_R += heading sum n_k(x) q_k, y_R' += heading sum (n_k v_k + dx/dt dn_k q_k), and rail,
// surface and guide move with it. The local DOFs are then [y, z, roll, yaw, the current
// deck piece's DOFs]; a deck row k gets the reaction +heading n_k Q_y (the wheel pushes the
// track with -Q_y; residual = internal - applied). The piece changes only in accept_step /
// reset_to_time (DeckFollower::update, then set_dofs), as WheelRailContact's rail elements.
//
// Active when constructed. Inactive (set_active(false)): residual and Jacobian exactly 0 (a
// wheel still on its rail; the Jacobian pattern is kept). state() evaluates the law in either
// case, so that a switch can look before it activates. The wheel's x is path.x(t).
// No root functions (IDA steps through the contact kinks by its error test).
// The Jacobian is forward-mode automatic differentiation (ceres::Jet) of the same law.
#pragma once

#include <array>
#include <memory>
#include <string>

#include "railquake/contact/wheel_rail_contact.h"
#include "railquake/system/component.h"
#include "railquake/system/state_memo.h"
#include "railquake/track/deck_rails.h"
#include "railquake/track/rail_input.h"

namespace railquake {

enum class TrackSurface { flat, sleepers };
enum class GuideDevice { none, external, internal };

struct PostDerailmentParameters {
  // Wheel.
  double nominal_radius = 0.43;            // r0 [m] [S]
  double contact_half_distance = 0.745;    // b [m] [S]
  double tread_gradient = 1.0 / 40.0;      // cone [S]
  double flange_height = 0.030;            // [m] [P]
  double flange_angle = 1.1344640137963142;  // 65 deg [E], as WheelRailParameters
  double flange_clearance = 0.006;         // flange face to rail gauge corner at eta = 0 [m] [E]
  // Back face of the flange 65 mm inside the nominal contact point [D]: back-to-back 1360 mm
  // [S] -> 0.680 m from the track centre, contact points at b = 0.745 m.
  double flange_back_offset = 0.065;       // [m]
  double wheel_width = 0.125;              // rim width, back face to outer face [m] [S]
  // Height of the outline above the tread [E]: above the top of the guide for a wheel on
  // the surface (0.235 - 0.030 = 0.205 m), so that the outer face meets the guide's side
  // and not its top corner; the rim and web there are within ~ 20 mm of the rim's face.
  double outline_height = 0.25;            // [m]
  // Rail: JIS 60 head width 65 mm [S].
  double rail_head_width = 0.065;          // [m]
  // Track surface.
  TrackSurface surface = TrackSurface::flat;
  // Rail top to track surface (slab / ladder concrete, or sleeper top) [E]: JIS 60 rail
  // 174 mm + pad and plate ~ 16 mm.
  double surface_depth = 0.19;             // [m]
  double sleeper_spacing = 0.58;           // [m] [E]
  double sleeper_width = 0.20;             // top width along x [m] [E]
  // Crib ballast below the sleeper tops [E]: a 0.38 m crib under a 0.46 m flange radius
  // sags 0.044 m, so a wheel at rest in a crib just misses the ballast.
  double ballast_depth = 0.05;             // [m]
  double first_sleeper_x = 0.0;            // centre of sleeper 0 (line x) [m]
  // Guide device: the paper's example is an external guard, 235 mm (variant 135 mm) [P].
  GuideDevice guide = GuideDevice::external;
  double guide_height = 0.235;             // above the track surface [m] [P]
  // External: rail field face to guide face [E]: the wheel width (125 mm) plus 35 mm of play,
  // so that a wheel derailed outwards can drop its flange beside the rail (its back face
  // 35 mm past the rail's field face when its outer face meets the guide) and is then held
  // between rail and guide.
  double external_guide_gap = 0.16;        // [m]
  // Internal: rail gauge face to guide face [E]: the partner's back face meets it after the
  // wheelset has moved 0.11 - 0.0325 = 77.5 mm, beyond the 70 mm derailment criterion, so
  // the guide catches derailed wheelsets and does not change when derailment is counted.
  double internal_guide_gap = 0.11;        // [m]
  double guide_width = 0.10;               // lateral width of the guide box [m] [E]
  // Contact law.
  double surface_stiffness = 1.5e8;        // 150 kN/mm (variant 4.0e8) [N/m] [P]
  // Wheel landing on the rail top [E]: the Hertz tangent stiffness of the running contact
  // at the static wheel load (1.3 GN/m, WheelRailParameters), pad flexibility neglected as
  // the prescribed-rail Hertz model does.
  double rail_vertical_stiffness = 1.3e9;  // [N/m]
  // Wheel against the rail's side [E]: the rail tilting spring k_p per wheel of
  // WheelRailParameters (the rail turns on its fasteners).
  double rail_lateral_stiffness = 3.0e7;   // [N/m]
  // Wheel against the guide (side or top) [E]: a steel or concrete curb anchored to the
  // slab, between the surface's 150 MN/m and the rail's 30 MN/m.
  double guide_stiffness = 1.0e8;          // [N/m]
  // Viscous ratio of every contact with damping_mass [E]: coefficient of restitution
  // exp(-pi zeta / sqrt(1 - zeta^2)) = 0.73 for the linear law, steel on steel or concrete.
  double damping_ratio = 0.1;
  double damping_mass = 1000.0;            // [kg]: half a 2 t wheelset [P]
  // The damper reaches full strength over this depth (tanh(d / depth)) [E], so the force is
  // continuous at first touch: the plain Kelvin-Voigt law (0 here) jumps to c d' there,
  // which at a sleeper edge (closing at ~ 5 m/s for 0.4 ms) is alone ~ 390 kN, an artefact
  // of the penalty law rather than an impact. 0.5 mm: about the static depth under a wheel
  // load (0.38 mm at 56.4 kN), a fraction of an impact's (2.6 mm at 1 m/s).
  double damping_onset_depth = 0.0005;     // [m]
  double friction = 0.3;                   // mu [E] (steel on steel; on concrete 0.3-0.5)
  double slip_speed = 0.01;                // v_reg of tanh(v / v_reg) [m/s] [E]
  double corner_blend = 0.001;             // [m] [E]; 0 = a sharp switch
  double max_penetration = 0.05;           // beyond: non-physical, recoverable [m]

  // Ceres style: false with a message naming the field, its value and the rule.
  bool IsValid(std::string* error) const;
};

// The outline and the boxes in the rail frame (from the parameters; see above).
struct PostDerailmentGeometry {
  double e_back, e_tip, e_root, e_out;   // back face, flange tip's face end, root, outer face
  double h_tip, h_root, h_out, h_top;
  double flange_radius, tread_radius;    // radius of each piece's lowest nominal point
  double rail_half_width, surface_h;     // rail box [-rail_half_width, +] x [surface_h, 0]
  // Guide box (for GuideDevice::none: where the external one would be).
  double guide_e0, guide_e1, guide_h0, guide_h1;
  // past_guide: innermost outline point beyond this (external, none), or outermost point
  // beyond this inwards (internal).
  double past_guide_e;
  static PostDerailmentGeometry from(const PostDerailmentParameters& p);
};

struct PostDerailmentState {
  double x = 0.0;        // line position
  double eta = 0.0;      // s (y - y_R) [m]
  double rise = 0.0;     // z + s b roll - z_R [m]
  // Normal forces on the wheel (sums over pieces, intervals and both push axes), >= 0 [N].
  double surface_force = 0.0, rail_force = 0.0, guide_force = 0.0;
  // Deepest surface penetration, signed (< 0: clearance of the lowest point) [m]; rail and
  // guide: the largest minimal-translation depth, 0 when clear [m].
  double surface_penetration = 0.0, rail_penetration = 0.0, guide_penetration = 0.0;
  double lateral_force = 0.0;    // total F_y on the wheel (vehicle frame) [N]
  double vertical_force = 0.0;   // total F_z on the wheel [N]
  double lateral_force_outward = 0.0;  // s lateral_force
  bool on_surface = false, on_rail = false, on_guide = false;
  // The wheel has passed the guide device laterally: external and none: its whole outline
  // beyond the external guide's far face (for none: where that face would be, so that
  // "deviation without a guide" is defined the same way); internal: its whole outline
  // inwards beyond the internal guide's far face.
  bool past_guide = false;
  // The side each lateral push acts towards, per pair [flange-rail, flange-guide,
  // tread-rail, tread-guide]: +1 outwards (+e), -1 inwards, 0 when the pair is apart or the
  // push is vertical only. Kept from the step a pair first touches until it separates.
  std::array<int, 4> push_sides{};
};

class PostDerailmentContact final : public Component {
 public:
  // std::invalid_argument for a side other than +-1, a missing wheelset DOF, a bad path, no
  // rail input, or invalid parameters. With a deck (which must outlive this):
  // std::out_of_range when x(0) is off the deck's line.
  PostDerailmentContact(WheelsetDofs wheelset, int side, WheelPath path,
                        PostDerailmentParameters params, std::shared_ptr<const RailInput> rails,
                        const DeckRails* deck = nullptr);
  std::string_view type_name() const override { return "post_derailment_contact"; }
  bool reads_dof_rates() const override { return false; }  // never reads q', v' (component.h)
  int side() const { return side_; }
  const WheelPath& path() const { return path_; }
  const PostDerailmentParameters& parameters() const { return p_; }
  const PostDerailmentGeometry& geometry() const { return g_; }
  const DeckRails* deck() const { return deck_; }
  int deck_piece() const { return follower_.active() ? follower_.piece().id : -1; }

  void set_active(bool on) {
    active_ = on;
    memo_.clear();
  }
  bool active() const { return active_; }

  // The contact's state at s. Asked for the same s again (the monitor, the run's observer and
  // accept_step all ask for each accepted step's), the last answer is handed back
  // (system/state_memo.h): the same numbers, one evaluation.
  PostDerailmentState state(const LocalState& s) const;

  bool keeps_step_history() const override { return true; }
  void accept_step(const LocalState& s) override;
  void reset_to_time(double t) override;

 protected:
  EvalStatus DoResidual(const LocalState& s, LocalVector r) const override;
  EvalStatus DoJacobian(const LocalState& s, double cj, LocalMatrix J) const override;

 private:
  static constexpr int kMaxLocal = 4 + DeckRails::kMaxTerms;
  template <class T>
  EvalStatus evaluate(double t, const T* q, const T* v, std::array<T, 4>& Q,
                      PostDerailmentState* out) const;
  template <int N>
  EvalStatus jacobian_n(const LocalState& s, LocalMatrix J) const;
  RailPointMotion rail(double t) const;
  double x_at(double t) const { return path_.x(t); }
  void deck_shape(double t, double* n, double* dn) const;
  void update_piece(double t);

  int side_;
  WheelPath path_;
  PostDerailmentParameters p_;
  PostDerailmentGeometry g_;
  std::shared_ptr<const RailInput> rails_;
  const DeckRails* deck_ = nullptr;
  DeckFollower follower_;
  bool active_ = true;
  std::array<int, 4> push_sides_{};  // PostDerailmentState::push_sides of the last accepted step
  mutable LocalStateMemo<PostDerailmentState, kMaxLocal> memo_;  // the last state(); cleared by every non-const method
};

}  // namespace railquake
