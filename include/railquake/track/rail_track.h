// The track on the structure (model.md section 4): two rails, each a line of Euler-Bernoulli
// beam elements in the lateral and in the vertical plane (four BeamLines), continuous across
// block joints, held by discrete fasteners (spring and damper, lateral and vertical) to the
// deck at the fastener spacing. Where the deck is (a linear combination of the structure's
// DOFs, e.g. y_block + (x - x_cg) yaw_block, or the ground) is the caller's: a DeckMap.
// Rail nodes sit at the fasteners (element length = fastener spacing), so every fastener
// acts on one rail node.
//
// Support (RailTrackOptions::support, model.md section 4): discrete fasteners are the
// DEFAULT, because they are what the track is. The alternative, RailSupport::winkler,
// smears each fastener over its spacing into a continuous (Winkler) elastic foundation,
// k_w = fastener stiffness / spacing and c_w = fastener damping / spacing per metre of rail,
// one WinklerFoundation per rail element. It is cheaper to integrate because it removes the
// fastener-passing excitation (a wheel at speed V sees the support stiffness vary at
// V / s: 120 Hz at 75 m/s on 0.625 m). Both differ from the continuous closed form by
// (beta s)^4 amounts (beta = (k_w / 4 EI)^(1/4); tests/rail_track_test.cpp, point load,
// largest nodal error / peak at s = 0.625 m): discrete, the discreteness, 1.9e-2 lateral /
// 5.6e-3 vertical; Winkler, the Hermite-cubic FE error of a beam on a continuous
// foundation with one element per spacing, 7.0e-3 / 2.4e-3 (0.004-0.005 (beta s)^4: not
// nodally exact, ~1e-4 only at s/4). The Winkler and discrete solutions differ by 1.2e-2 /
// 3.3e-3 (0.6 of the discrete error) under a load at a fastener.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "railquake/structure/deck_point.h"
#include "railquake/system/component.h"
#include "railquake/system/system.h"
#include "railquake/track/beam_element.h"
#include "railquake/track/beam_line.h"

namespace railquake {

enum class TrackDirection { lateral = 0, vertical = 1 };

// One fastener: spring k and damper c between a rail DOF and a deck point,
//   F = k (q_rail - u_deck) + c (v_rail - v_deck), on the rail; -c_j F on each deck DOF.
// Deck terms on the same DOF are summed and terms whose coefficient is (or sums to) zero
// dropped. std::invalid_argument for: rail < 0, a deck DOF < 0 (the ground is an empty
// DeckPoint), a deck term on the rail DOF itself, a non-finite coefficient, k or c < 0 or
// not finite.
class Fastener final : public Component {
 public:
  Fastener(DofId rail, DeckPoint deck, double stiffness, double damping);
  std::string_view type_name() const override { return "fastener"; }
  std::vector<std::pair<int, int>> jacobian_structure() const override;
  // Holds the same rail DOF to another deck point (a rail node of a moving window, recycled
  // to another x): the same rules as the constructor; bumps coupling_version(). Outside a
  // residual only.
  void relocate(const DeckPoint& deck);
  DofId rail_dof() const { return dofs().front(); }
  // The rail DOF's offset (a re-seated node of a moving window, see BeamElement::
  // set_offsets): the rail is at q + a + b (t - t_a) with rate v + b. Zero by default.
  void set_rail_offset(double a, double b, double t_a) {
    a_ = a;
    b_ = b;
    t_a_ = t_a;
  }

 private:
  EvalStatus DoResidual(const LocalState& s, LocalVector r) const override;
  EvalStatus DoJacobian(const LocalState& s, double cj, LocalMatrix J) const override;
  std::vector<double> coefficients_;  // local: [1 (rail), -c_1, -c_2, ...]
  double k_, c_;
  double a_ = 0.0, b_ = 0.0, t_a_ = 0.0;
};

// One rail element on a continuous elastic foundation (the smeared fasteners): a distributed
// spring k_w [N/m per m] and dashpot c_w [N s/m per m] between the rail's Hermite deflection
// w(x) = N(x) q_e and the deck's displacement, linear over the element between the deck
// points at its two ends: u_d(x) = (1 - s) D_i + s D_j, s = (x - x_i) / L. With the
// relative displacement d(x) = N q_e - u_d, the consistent forces are
//   rail DOFs:  f = int_0^L N^T (k_w d + c_w d_dot) dx,
//   deck:       -int_0^L [(1 - s), s]^T (k_w d + c_w d_dot) dx, through D_i's and D_j's
//               coefficients.
// Written as d(x) = sum_l g_l(x) q_l over the local DOFs (g the Hermite N for the rail,
// -(1-s) a_m - s b_m for a deck DOF with coefficients a_m in D_i and b_m in D_j), the
// residual is G (k_w q + c_w v) with G_lm = int g_l g_m dx, computed once by 4-point
// Gauss-Legendre, exact for these degree <= 6 products (the rail block is k_w times the
// consistent-mass pattern L/420 [156 22L 54 -13L; ...]).
// Local DOFs: the rail element's DOFs that are >= 0 (a -1 is held at zero and skipped), in
// [w_i, theta_i, w_j, theta_j] order, then the deck DOFs in first-appearance order (D_i's
// terms, then D_j's); terms on the same DOF are summed and a deck DOF whose coefficients
// are (or sum to) zero at both ends is dropped. std::invalid_argument for: length <= 0 or
// not finite, a deck DOF < 0 (the ground is an empty DeckPoint), a deck term on one of the
// rail DOFs, a repeated rail DOF, a non-finite coefficient, k_w or c_w < 0 or not finite,
// no rail DOF >= 0.
class WinklerFoundation final : public Component {
 public:
  WinklerFoundation(std::array<DofId, 4> rail, double length, const DeckPoint& deck_i,
                    const DeckPoint& deck_j, double stiffness_per_length,
                    double damping_per_length);
  std::string_view type_name() const override { return "winkler_foundation"; }
  // (row, col) where G_lm != 0: q columns when k_w != 0, v columns when c_w != 0.
  std::vector<std::pair<int, int>> jacobian_structure() const override;
  // G (local order): the forces are G (k_w q + c_w v).
  const Eigen::MatrixXd& gram() const { return G_; }

 private:
  EvalStatus DoResidual(const LocalState& s, LocalVector r) const override;
  EvalStatus DoJacobian(const LocalState& s, double cj, LocalMatrix J) const override;
  Eigen::MatrixXd G_;
  double k_, c_;
};

// How the rails are held to the deck (see the file comment): discrete is the default.
enum class RailSupport { discrete = 0, winkler = 1 };

// A window of rail that moves with the train, instead of rail over the whole track
// (issue 19's "moving active window"). Only `length` of rail is modelled, as num_nodes()
// slots per line, over the physical nodes [p0, p0 + N - 1] of the track's grid
// (x_start + p * fastener_spacing). The slot of node p is p mod N, so a node keeps its DOFs
// while it is in the window, and a wheel's element DOFs never change because the window
// moved. The lines are rings of N elements (slot j to slot j + 1 mod N) of which one, the
// seam between the front node's slot and the back's, is disabled.
//
// The window steps by `block` (rounded to whole spacings) as a point moving at `velocity`
// along x from t0 would need: with k(t) = floor(|velocity| (t - t0) / block), its lower end
// is lower + k block for velocity > 0 and lower - k block for velocity < 0 (snapped down to
// a node; clamped to the track). So a region [r0, r0 + W] moving at the velocity stays
// inside it for length >= W + block when lower = r0 (velocity >= 0) or lower = r0 - block
// (velocity < 0).
//
// At a step, on an accepted step (the window's own component, "<name>.window"), the nodes
// that left behind are re-seated ahead: their fasteners relocated to the deck at the new x,
// and the node put on the unloaded rail there (laterally the deck's displacement and
// velocity, the rotation the deck's slope, a central difference of the deck map over
// +-1 mm, and its rate; vertically zero: the deck map's vertical points are the ground here
// and the rail carries no self-weight in this model). Not by changing the state (a jump
// would void a multistep integrator's history and cost a restart: measured about 300 IDA
// steps each on the 8-car sub case) but by offsets: the slot's DOFs keep their continuous
// values and the node is at w + a + b (t - t_seat), rate v + b, with a and b set at the
// step (BeamElement::set_offsets, Fastener::set_rail_offset, RailSample::offset_*). Only
// the node's acceleration jumps, as at any change of load. The error against the whole
// rail is the rail's own motion ahead of the window's front and behind its back, and the
// idle rail's mass and fastener forces on the structure; keep a margin of many decay
// lengths (1 / beta = 0.5-0.7 m for the JIS 60 rail) between the wheels and the window's
// ends (tests/rail_track_test.cpp and tests/slow/coupled_rails_test.cpp measure it).
// Off when length == 0.
struct RailWindowOptions {
  double length = 0.0;    // m of rail modelled; 0: the whole track (no window)
  double block = 10.0;    // m the window steps by (>= one spacing, <= length - two spacings)
  double lower = 0.0;     // m, the window's lower end at t0 (snapped down to a node)
  double velocity = 0.0;  // m/s along x (signed): the motion of the region it must hold
  double t0 = 0.0;        // s
};

struct RailTrackOptions {
  double x_start = 0.0, x_end = 0.0;  // m; nodes every fastener_spacing from x_start
  double fastener_spacing = 0.625;    // m (parameters.md [E])
  double gauge = 1.5;                 // m between the rails' centre lines (1435 mm gauge + head)
  // JIS 60 kg (parameters.md [S]): E 206 GPa, I lateral 512 cm4, I vertical 3090 cm4, 60.8 kg/m.
  double young_modulus = 206e9;
  double inertia_lateral = 512e-8, inertia_vertical = 3090e-8;
  double mass_per_length = 60.8;
  double stiffness_damping = 1e-5;  // s, Rayleigh beta of the rail (numerics.md: tames kHz modes)
  // Per rail seat (parameters.md [E]): 30 MN/m lateral, 60 MN/m vertical; dampers [E].
  double fastener_lateral_stiffness = 30e6, fastener_vertical_stiffness = 60e6;
  double fastener_lateral_damping = 1e4, fastener_vertical_damping = 1e4;  // N s/m
  // discrete (default): one Fastener per rail node; winkler: the fasteners smeared into a
  // WinklerFoundation per rail element (k / spacing, c / spacing).
  RailSupport support = RailSupport::discrete;
  RailWindowOptions window;  // off by default (length 0)
  // Ceres style: false with a message naming the option, its value and the rule. x_end -
  // x_start must be a whole number n >= 1 of fastener_spacing within 1e-9 relative (of the
  // length); EI terms, mass and gauge > 0; fastener stiffnesses > 0 (a zero one leaves the
  // rail floating); dampings and stiffness_damping >= 0; everything finite; support one of
  // the enumerators. A window (length > 0): length and block finite, block at least one
  // spacing and at most length minus two spacings (after rounding to whole spacings),
  // length at most the track's, lower, velocity and t0 finite, support discrete (a smeared
  // foundation's pieces are not relocated).
  bool IsValid(std::string* error) const;
};

// deck(x, rail (0 = left, y > 0; 1 = right), direction) -> where that fastener holds.
using DeckMap = std::function<DeckPoint(double x, int rail, TrackDirection direction)>;

class RailTrack {
 public:
  // Adds the four beam lines ("<name>.L.y", "<name>.L.z", "<name>.R.y", "<name>.R.z"; free
  // ends) and, with RailSupport::discrete, one fastener per rail node per direction
  // ("<line>.f<i>"), with RailSupport::winkler one WinklerFoundation per rail element per
  // direction ("<line>.wf<e>", from the deck points of its two end nodes); either way
  // deck(node_x(i), rail, direction) is called once per node and direction.
  // std::invalid_argument when the options are invalid (the IsValid message), when deck is
  // empty, or from Fastener / WinklerFoundation.
  //
  // With a window (RailTrackOptions::window), the four lines are rings of num_nodes()
  // slots ("<line>.w<j>", "<line>.r<j>", elements "<line>.e<j>", fasteners "<line>.f<j>"),
  // placed at t0, plus the window's component "<name>.window" (its DOFs: every slot's and
  // every deck DOF the deck map gives over the track, read on the accepted steps where the
  // window moves; it evaluates nothing). deck is kept and called again for
  // the nodes re-seated at each step of the window.
  RailTrack(System& system, const std::string& name, const RailTrackOptions& options,
            const DeckMap& deck);
  RailTrack(const RailTrack&) = delete;  // its window component points to it
  RailTrack& operator=(const RailTrack&) = delete;
  const RailTrackOptions& options() const { return options_; }
  bool windowed() const { return window_slots_ > 0; }
  // rail 0 (left) or 1 (right); std::out_of_range otherwise. Without a window only
  // (std::logic_error with one: its lines are rings, see deflection_dof).
  const BeamLine& line(int rail, TrackDirection direction) const;
  // The nodes modelled: the whole track's, or the window's slots.
  int num_nodes() const;
  // Where node `node` is now: x_start + node * fastener_spacing, or, with a window, the x of
  // the physical node that slot holds now; std::out_of_range off 0 .. num_nodes()-1.
  double node_x(int node) const;
  // The DOFs of node `node` (a slot with a window) of one rail line.
  DofId deflection_dof(int rail, TrackDirection d, int node) const;
  DofId rotation_dof(int rail, TrackDirection d, int node) const;
  // The window's lower end now (x of its back node for velocity >= 0); x_start without one.
  double window_lower() const;
  // Window steps taken so far.
  int window_steps() const { return window_steps_; }
  // ---- The rail at a point: the interface of the wheel/rail contact (issue 6) ----------
  //
  // One rail in one direction at x: the element holding x (BeamLine::element_at: at an
  // interior node the element that starts there, at x_end the last one), its four DOFs and
  // the Hermite shape functions there (BeamElement::shape / shape_dx at the local
  // coordinate), so that the rail's displacement and slope at x are
  //   u(x) = sum_k n_k q[dofs_k],   u'(x) = sum_k dn_k q[dofs_k]
  // (terms whose DOF is -1 are skipped: that DOF is held at zero; the track's beam lines
  // have free ends, so none is held here, but a caller should keep the convention).
  // A local coordinate within 1e-12 of 0 or 1 is taken at the node: there n = (1, 0, 0, 0),
  // dn = (0, 1, 0, 0) (or (0, 0, 1, 0), (0, 0, 0, 1)) exactly, so u and u' are that node's
  // deflection and rotation DOFs bit for bit. x within 1e-9 relative (of the length) beyond
  // an end is taken at the end; further off, std::out_of_range (also for rail not 0 or 1).
  //
  // How a moving contact (a Component, like MovingSpring in moving_load.h) uses it:
  //  * Its local DOFs are the sample's element DOFs (those >= 0) plus its own (the wheel's).
  //  * Kinematics: u = sum n_k q_k, u' = sum dn_k q_k, and the material rate of the rail
  //    under a point moving at speed V is sum n_k v_k + V u' (velocity() below is the first
  //    part only; the contact adds V * slope()).
  //  * A force F on the rail at x (along +u) is the generalised force n_k F on DOF k. In
  //    this code's residual (internal minus applied force: BeamElement's M a + C v + K q,
  //    MovingForce's r_k -= P n_k) row k gets -n_k F.
  //  * Jacobian: with F = F(u, u', u_dot, own DOFs),
  //      d(n_k F)/dq_m = n_k (dF/du n_m + (dF/du' + V dF/du_dot) dn_m),
  //      d(n_k F)/dv_m = n_k dF/du_dot n_m;
  //    a force that depends on u alone gives d(n_k F)/dq_m = n_k n_m dF/du (the residual
  //    rows, -n_k F, take minus these).
  //  * When the point crosses a node into the next element its element, and so its DOF
  //    list, changes. That is changed only in accept_step (never inside a residual), by
  //    Component::set_dofs, which bumps coupling_version(); the assembler then rebuilds the
  //    component's scatter maps and the CSC pattern (Assembler::update_coupling). Between
  //    two accepted steps the integrator may evaluate the residual at a trial time where the
  //    point is already past the node: MovingBeamLoad couples a window of elements (the one
  //    under the point and at least one ahead) and returns EvalStatus::recoverable when the
  //    point is outside it, so that the step is retried shorter.
  struct RailSample {
    int element = -1;      // the element of the track's grid (from x_start), window or not
    double x_left = 0.0;   // m, where that element starts
    double length = 0.0;   // m, its length (the fastener spacing)
    std::array<DofId, 4> dofs{-1, -1, -1, -1};  // [w_i, theta_i, w_j, theta_j]; -1: held
    std::array<double, 4> n{};   // Hermite shape functions at x: u(x) = sum n_k q_k
    std::array<double, 4> dn{};  // their x-derivatives [1/m]: u'(x) = sum dn_k q_k
    // A moving window's re-seated nodes carry offsets (RailWindowOptions): DOF k's value is
    // q_k + offset_a[k] + offset_b[k] (t - offset_t[k]) and its rate v_k + offset_b[k], so
    //   u(x, t) = sum n_k (q_k + c_k(t)),  u'(x, t) = sum dn_k (q_k + c_k(t)).
    // All zero without a window and for nodes not re-seated yet.
    std::array<double, 4> offset_a{}, offset_b{}, offset_t{};
  };
  // With a window, x must lie in the window now (std::out_of_range otherwise).
  RailSample sample(int rail, TrackDirection d, double x) const;

  // The rail's displacement, slope (du/dx, the rotation DOF at a node) and velocity at the
  // fixed point x, from sample(): q and v are indexed by DofId (the first num_dofs entries
  // of the assembled y, or of y' for v, serve; std::out_of_range when too short). velocity
  // is the displacement of the velocity vector (the rate at fixed x): a point moving along
  // the rail at speed V sees the material rate velocity(v, ..) + V * slope(q, ..), and the
  // contact adds that V term itself. Here for the contact, tests and output.
  // With a window, the time t of the state is needed (a re-seated node's offsets depend on
  // it): the overloads without t throw std::logic_error there once a node was re-seated.
  double displacement(const std::vector<double>& q, int rail, TrackDirection d, double x) const;
  double slope(const std::vector<double>& q, int rail, TrackDirection d, double x) const;
  double velocity(const std::vector<double>& v, int rail, TrackDirection d, double x) const;
  double displacement(const std::vector<double>& q, int rail, TrackDirection d, double x, double t) const;
  double slope(const std::vector<double>& q, int rail, TrackDirection d, double x, double t) const;
  double velocity(const std::vector<double>& v, int rail, TrackDirection d, double x, double t) const;

 private:
  friend class RailWindowComponent;
  void build_window(System& system, const std::string& name, const DeckMap& deck);
  // The lower physical node the window needs at t (clamped to the track).
  int window_p0_at(double t) const;
  // Moves the window to lower node p0 at time t, q and v the state by DofId (the deck's and
  // the slots'): the slots that change node get their fasteners relocated and the offsets
  // that put them on the deck there; the seam moves.
  void move_window(int p0, double t, const std::vector<double>& q, const std::vector<double>& v);
  int slot_of(int p) const { return ((p % window_slots_) + window_slots_) % window_slots_; }
  struct Ring;
  const Ring& ring(int rail, TrackDirection d) const;  // with a window; rail checked
  DofId node_dof(int rail, TrackDirection d, int node, bool rotation) const;

  RailTrackOptions options_;
  int num_elements_ = 0;
  std::vector<BeamLine> lines_;  // L.y, L.z, R.y, R.z (without a window)
  // With a window: per line (L.y, L.z, R.y, R.z) the slot DOFs, elements and fasteners.
  // A re-seated node's offsets: it is at w + aw + bw (t' - t), r + ar + br (t' - t).
  struct NodeOffset {
    double aw = 0.0, bw = 0.0, ar = 0.0, br = 0.0, t = 0.0;
  };
  struct Ring {
    std::vector<DofId> w, r;
    std::vector<NodeOffset> offset;  // per slot
    std::vector<BeamElement*> elements;
    std::vector<Fastener*> fasteners;
    int rail = 0;
    TrackDirection direction = TrackDirection::lateral;
  };
  std::vector<Ring> rings_;
  DeckMap deck_;
  int window_slots_ = 0, window_block_nodes_ = 0, window_p0_ = 0, window_p_start_ = 0;
  int window_steps_ = 0;
};

}  // namespace railquake
