// Linearised modal analysis of any assembled system about a state (t, y, y'), typically the
// static equilibrium: eigenvalues, natural frequencies, damping ratios and mode shapes, for
// a railway car's rigid-body modes (bounce, pitch, roll, yaw...) and, with creep forces,
// hunting stability (the largest real part crossing zero as the speed grows).
//
// Linearisation. The assembled residual F(t, y, y') = 0 (numerics.md), y = [q, v, z],
// perturbed about the state gives the pencil  E dy' + J0 dy = 0  with
//   J0 = dF/dy   = Assembler Jacobian at cj = 0,
//   E  = dF/dy'  = (J(cj = s) - J(0)) / s   (J is linear in cj; s a power of two, see .cpp).
// Its mechanical blocks are M = dF_v/dv', C = dF_v/dv, K = dF_v/dq.
//
// What happens to each kind of variable (nothing is dropped silently):
//  - DOFs not listed in ModalOptions::dofs (when given) are held at their state value:
//    their q and v rows and columns are removed (a clamped constraint).
//  - Algebraic internal variables (Component::internal_is_differential false, index 1):
//    eliminated exactly by the Schur complement J0_dd - J0_da J0_aa^-1 J0_ad (their rows and
//    columns of E must be zero: an algebraic law may not contain a derivative).
//  - Differential internal variables z (a Maxwell damper's stroke, a hysteretic state...):
//    kept in the first-order state x = [q, v, z_d]; they add eigenvalues (e.g. the real
//    relaxation root of a Maxwell element) and their part of each eigenvector is reported.
//  - Massless DOFs (a zero row of E in F_v and a zero column of E in v): the same exact
//    Schur elimination of those (row, column) pairs; this needs J0 on them nonsingular, i.e.
//    a damper on the massless node (a massless node on springs only is index 2: refused).
// Then A = -E_dd^-1 J0_red, balanced (diagonal similarity, Parlett & Reinsch 1969), and all
// eigenpairs A x = lambda x from Eigen::EigenSolver (real Schur form; complex pairs come out
// exactly conjugate). Dense: O(n^3) in the retained state size; select DOFs for big models.
//
// Undamped modes: K phi = w^2 M phi with Eigen::GeneralizedSelfAdjointEigenSolver when M
// and K are symmetric and M positive definite (C and internal damping ignored; K holds the
// differential internal variables at their state value, i.e. the instantaneous stiffness).
// Creep makes K non-symmetric: that is expected, the undamped problem is then skipped and
// said so; the state-space eigenvalues above are complete in every case.
#pragma once

#include <complex>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "railquake/system/assembler.h"

namespace railquake {

enum class ModalStatus {
  completed,
  invalid_options,     // ModalOptions::IsValid failed, an unknown DOF name, wrong sizes
  evaluation_failure,  // the Jacobian callback returned recoverable or fatal at the state
  singular_system,     // index > 1 (singular algebraic block or singular E after elimination)
  eigensolver_failure  // Eigen's QR iteration did not converge
};
const char* to_string(ModalStatus s);

struct ModalOptions {
  // Mechanical DOFs (by System name) to keep; empty = all. The others are held fixed.
  std::vector<std::string> dofs;
  // Modes with frequency |lambda| / 2 pi above this are left out of ModalResult::modes
  // (eigenvalues and max_real_part still cover all). [Hz], > 0, may be +infinity.
  double max_frequency_hz = std::numeric_limits<double>::infinity();
  // |lambda| at or below which an eigenvalue counts as zero (a free rigid-body motion, whose
  // defective double root round-off splits by about sqrt(eps ||A||)). [rad/s], >= 0.
  // Unset: 100 sqrt(eps ||A_balanced||_1).
  std::optional<double> zero_eigenvalue_threshold;
  // Re(lambda) above which a mode counts as growing (ModalResult::stable() false). [1/s],
  // >= 0. Unset: 100 eps ||A_balanced||_1, the eigenvalues' round-off level, so that an
  // undamped mode (Re = +-1e-15) does not read as unstable.
  std::optional<double> growth_rate_threshold;
  // max |X - X^T| <= symmetry_tolerance * max |X| counts as symmetric (M, C, K), in (0, 1).
  double symmetry_tolerance = 1e-10;
  bool compute_undamped = true;
  bool IsValid(std::string* error) const;
};

// The linearised system about a state, after holding unselected DOFs and eliminating the
// algebraic internal variables (see the header comment).
struct LinearisedSystem {
  ModalStatus status = ModalStatus::completed;
  std::string message;

  std::vector<DofId> dof_ids;            // retained mechanical DOFs, in System order
  std::vector<std::string> dof_names;
  std::vector<std::string> internal_names;  // differential internals: "<component>.z<k>"
  int num_algebraic_eliminated = 0;      // algebraic internal variables eliminated

  // Over the retained DOFs (n x n): M = dF_v/dv', C = dF_v/dv, K = dF_v/dq.
  Eigen::MatrixXd M, C, K;
  // First-order pencil over x = [q (n), v (n), z_d (m)]:  E x' + J0 x = 0.
  Eigen::MatrixXd E, J0;

  bool M_symmetric = false, C_symmetric = false, K_symmetric = false;
  bool M_positive_definite = false;
  double K_asymmetry = 0.0;  // max |K - K^T| / max |K|

  int num_dofs() const { return static_cast<int>(dof_ids.size()); }
  int num_internal() const { return static_cast<int>(internal_names.size()); }
  bool ok() const { return status == ModalStatus::completed; }
};

// Evaluates the Jacobian three times at (t, y, y') (after assembler.reset_to_time(t), so
// that moving components are anchored at t). Failures are reported in status and message.
LinearisedSystem linearise(Assembler& assembler, double t, std::span<const double> y,
                           std::span<const double> yp, const ModalOptions& options = {});

enum class ModeKind {
  oscillatory,      // a complex pair (the one with Im(lambda) > 0 is reported)
  non_oscillatory,  // a real eigenvalue (overdamped, relaxation, divergence)
  zero              // |lambda| <= zero threshold: rigid-body / neutral
};
const char* to_string(ModeKind k);

// DOF ids and names shared by every mode of one analysis.
struct DofTable {
  std::vector<DofId> ids;
  std::vector<std::string> names;
};

struct Mode {
  std::complex<double> eigenvalue;
  ModeKind kind = ModeKind::oscillatory;
  double frequency_hz = 0.0;         // |lambda| / 2 pi (undamped natural frequency)
  double damped_frequency_hz = 0.0;  // |Im lambda| / 2 pi
  // -Re(lambda) / |lambda|: in (-1, 1) for a pair, +-1 for a real root; NaN for kind zero.
  double damping_ratio = 0.0;
  // Displacement part of the eigenvector over the retained DOFs, scaled so that its largest
  // |component| is 1 and that component is real and positive.
  Eigen::VectorXcd shape;
  // Differential internal variables' part, with the same scaling (not normalised itself).
  Eigen::VectorXcd internal_shape;
  // True when the displacement part is negligible (a pure internal-variable mode, e.g. a
  // Maxwell relaxation with the DOFs held): shape is then scaled by internal_shape's largest.
  bool internal_dominated = false;
  // Kinetic-energy share per DOF, |phi_i|^2 M_ii / sum_j |phi_j|^2 M_jj (diagonal of M, so
  // that metres and radians compare through mass and inertia); sums to 1. Falls back to
  // |phi_i|^2 / sum when M has no positive diagonal.
  Eigen::VectorXd participation;
  std::shared_ptr<const DofTable> dofs;
};

struct UndampedMode {
  double omega_squared = 0.0;  // w^2 [rad^2/s^2]; negative = static divergence
  double frequency_hz = 0.0;   // sqrt(max(w^2, 0)) / 2 pi
  Eigen::VectorXd shape;       // largest |component| = 1 and positive
  double modal_mass = 0.0;     // shape' M shape
  double modal_stiffness = 0.0;  // shape' K shape
};

struct ModalResult {
  ModalStatus status = ModalStatus::completed;
  std::string message;
  LinearisedSystem linearised;
  std::shared_ptr<const DofTable> dofs;

  std::vector<std::complex<double>> eigenvalues;  // all, sorted by |lambda| then Re
  std::vector<Mode> modes;   // Im >= 0, frequency <= cutoff, sorted by frequency
  double zero_threshold = 0.0;  // the one used [rad/s]
  double growth_rate_threshold = 0.0;  // the one used [1/s]
  int num_zero_eigenvalues = 0;
  // Largest Re(lambda) over eigenvalues that are not zero (all frequencies); -inf if none.
  // > growth_rate_threshold: unstable (a growing mode: hunting, flutter, divergence).
  double max_real_part = -std::numeric_limits<double>::infinity();

  bool undamped_computed = false;
  std::string undamped_note;  // why not, or what K means here
  std::vector<UndampedMode> undamped_modes;  // ascending w^2, frequency <= cutoff

  bool ok() const { return status == ModalStatus::completed; }
  bool stable() const { return ok() && max_real_part <= growth_rate_threshold; }
  std::string report() const;
};

ModalResult modal_analysis(Assembler& assembler, double t, std::span<const double> y,
                           std::span<const double> yp, const ModalOptions& options = {});

// Largest Re(lambda) over the non-zero eigenvalues at the state (the stability margin's
// opposite); NaN when the analysis fails.
double max_real_part(Assembler& assembler, double t, std::span<const double> y,
                     std::span<const double> yp, const ModalOptions& options = {});

struct DofParticipation {
  DofId dof = -1;
  std::string name;
  double share = 0.0;      // Mode::participation entry
  double amplitude = 0.0;  // |shape entry|
};
// The k DOFs with the largest participation (kinetic-energy share), largest first.
std::vector<DofParticipation> dominant_dofs(const Mode& mode, int k);

// A stability boundary in a parameter p (e.g. running speed for the critical hunting
// speed): bisection on the sign of margin(p) = max real part at p, between lo and hi whose
// margins have opposite signs. Finds one crossing in the bracket (any odd number of them
// inside brackets one), to |hi - lo| <= tolerance. The free max_real_part is a suitable
// margin where the modes near the boundary are damped away from it; an undamped neutral
// system sits at Re = +-round-off, whose sign means nothing.
// A failed bracket (no sign change, NaN margin, bad arguments) gives found = false and why.
struct StabilityBoundary {
  bool found = false;
  double parameter = 0.0;       // midpoint of the final bracket
  double lo = 0.0, hi = 0.0;    // final bracket
  double margin_lo = 0.0, margin_hi = 0.0;
  int evaluations = 0;
  std::string message;
};
StabilityBoundary find_stability_boundary(const std::function<double(double)>& margin,
                                          double lo, double hi, double tolerance,
                                          int max_evaluations = 200);

}  // namespace railquake
