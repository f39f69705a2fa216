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

 private:
  EvalStatus DoResidual(const LocalState& s, LocalVector r) const override;
  EvalStatus DoJacobian(const LocalState& s, double cj, LocalMatrix J) const override;
  std::vector<double> coefficients_;  // local: [1 (rail), -c_1, -c_2, ...]
  double k_, c_;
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
  // Ceres style: false with a message naming the option, its value and the rule. x_end -
  // x_start must be a whole number n >= 1 of fastener_spacing within 1e-9 relative (of the
  // length); EI terms, mass and gauge > 0; fastener stiffnesses > 0 (a zero one leaves the
  // rail floating); dampings and stiffness_damping >= 0; everything finite; support one of
  // the enumerators.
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
  RailTrack(System& system, const std::string& name, const RailTrackOptions& options,
            const DeckMap& deck);
  const RailTrackOptions& options() const { return options_; }
  // rail 0 (left) or 1 (right); std::out_of_range otherwise.
  const BeamLine& line(int rail, TrackDirection direction) const;
  int num_nodes() const;
  // x_start + node * fastener_spacing; std::out_of_range off 0 .. num_nodes()-1.
  double node_x(int node) const;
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
    int element = -1;
    std::array<DofId, 4> dofs{-1, -1, -1, -1};  // [w_i, theta_i, w_j, theta_j]; -1: held
    std::array<double, 4> n{};   // Hermite shape functions at x: u(x) = sum n_k q_k
    std::array<double, 4> dn{};  // their x-derivatives [1/m]: u'(x) = sum dn_k q_k
  };
  RailSample sample(int rail, TrackDirection d, double x) const;

  // The rail's displacement, slope (du/dx, the rotation DOF at a node) and velocity at the
  // fixed point x, from sample(): q and v are indexed by DofId (the first num_dofs entries
  // of the assembled y, or of y' for v, serve; std::out_of_range when too short). velocity
  // is the displacement of the velocity vector (the rate at fixed x): a point moving along
  // the rail at speed V sees the material rate velocity(v, ..) + V * slope(q, ..), and the
  // contact adds that V term itself. Here for the contact, tests and output.
  double displacement(const std::vector<double>& q, int rail, TrackDirection d, double x) const;
  double slope(const std::vector<double>& q, int rail, TrackDirection d, double x) const;
  double velocity(const std::vector<double>& v, int rail, TrackDirection d, double x) const;

 private:
  RailTrackOptions options_;
  int num_elements_ = 0;
  std::vector<BeamLine> lines_;  // L.y, L.z, R.y, R.z
};

}  // namespace railquake
