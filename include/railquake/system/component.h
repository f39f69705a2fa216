// A model component: a small piece of physics that contributes a local residual and a
// local Jacobian on its own local indices. Assembly (system/assembler.h) alone knows
// where those land in the global state y = [q, v, z] (numerics.md).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace railquake {

// Index of a mechanical degree of freedom in a System (0 .. num_dofs-1).
using DofId = int;

// The three-way return of every callback, as SUNDIALS expects: ok, recoverable (the
// integrator retries with a smaller step, e.g. a non-physical penetration), fatal.
enum class EvalStatus : int { ok = 0, recoverable = 1, fatal = -1 };

// Worst of two statuses (fatal beats recoverable beats ok).
inline EvalStatus worst(EvalStatus a, EvalStatus b) {
  if (a == EvalStatus::fatal || b == EvalStatus::fatal) return EvalStatus::fatal;
  if (a == EvalStatus::recoverable || b == EvalStatus::recoverable) return EvalStatus::recoverable;
  return EvalStatus::ok;
}

// The state a component sees, in its own local order:
//   q, v : displacements and velocities of its DOFs (dofs() order), size num_dofs()
//   z    : its own internal variables, size num_internal()
//   qp, vp, zp : their time derivatives.
struct LocalState {
  double t = 0.0;
  std::span<const double> q, v, z;
  std::span<const double> qp, vp, zp;
};

// Local residual rows: [ F_v for each DOF (num_dofs), F_z for each internal (num_internal) ]
//   F_v = M v' + f_int(t, q, v, z) - f_ext(t)   (summed over components by assembly)
// Local Jacobian: rows as above, columns [ q (num_dofs), v (num_dofs), z (num_internal) ],
//   J = dF/dy + cj dF/dy'.
using LocalVector = Eigen::Ref<Eigen::VectorXd>;
using LocalMatrix = Eigen::Ref<Eigen::MatrixXd>;

class Component {
 public:
  virtual ~Component() = default;
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;

  // What it is: "linear_spring", "beam_element", ... and a name given by the model.
  virtual std::string_view type_name() const = 0;
  const std::string& name() const { return name_; }
  void set_name(std::string name) { name_ = std::move(name); }

  const std::vector<DofId>& dofs() const { return dofs_; }
  int num_dofs() const { return static_cast<int>(dofs_.size()); }
  int num_internal() const { return num_internal_; }
  int num_rows() const { return num_dofs() + num_internal_; }
  int num_cols() const { return 2 * num_dofs() + num_internal_; }

  // Checks sizes, then calls DoResidual. `r` is zeroed before the call.
  EvalStatus residual(const LocalState& s, LocalVector r) const;
  // The same for a caller that keeps `r` all zero between calls (the assembler zeroes each
  // entry as it adds it into F): no zeroing here, which for the few entries of a spring is a
  // call of memset per component per residual. Debug builds check that r is zero
  // (std::logic_error otherwise).
  EvalStatus residual_on_zeroed(const LocalState& s, LocalVector r) const;
  // Checks sizes, then calls DoJacobian. `J` is zeroed before the call.
  EvalStatus jacobian(const LocalState& s, double cj, LocalMatrix J) const;

  // Structurally non-zero (row, col) pairs of the local Jacobian. Default: dense.
  virtual std::vector<std::pair<int, int>> jacobian_structure() const;

  // Internal variables: differential (a rate law, z' appears) or algebraic (index 1), and
  // their initial values.
  virtual bool internal_is_differential(int /*k*/) const { return true; }
  virtual double internal_initial_value(int /*k*/) const { return 0.0; }

  // False for a component that never reads the rates q', v' of its DOFs (LocalState::qp,
  // vp) in any of its calls, only its internals' z': assembly then gathers only z' for it
  // (a gather is a copy per column per residual, and most components are springs, dampers
  // and contacts that read no rate of their DOFs) and hands it q', v' as quiet NaNs, so
  // a component that says false and reads them after all computes NaN, which every run
  // and test sees (tests/assembler_rates_test.cpp). Default: true.
  virtual bool reads_dof_rates() const { return true; }

  // Event (root) functions, signed so that a crossing changes sign (numerics.md: a root
  // function that is zero on both sides of a crossing makes IDA fail).
  virtual int num_roots() const { return 0; }
  virtual void roots(const LocalState& /*s*/, std::span<double> /*g*/) const {}

  // True for a component with step history (a hysteresis, a contact that moves between
  // elements, a switch of law): the assembler calls its accept_step after every accepted
  // step. False (the default): the assembler gathers nothing for it after accepted steps.
  // A component that overrides accept_step says true here; one that forgets is caught at
  // the first accepted step (std::logic_error naming it: its override ran instead of the
  // default, which the assembler calls once on every component to check).
  virtual bool keeps_step_history() const { return false; }
  // Called after every accepted step (never inside the residual) on a component that keeps
  // step history: the only place where history may change. A component whose coupling
  // changes here (a moving contact entering another element) calls set_dofs(), which bumps
  // coupling_version().
  virtual void accept_step(const LocalState& /*s*/) { default_accept_step_ran_ = true; }
  // True once this default accept_step has run (the assembler's check of the contract).
  bool default_accept_step_ran() const { return default_accept_step_ran_; }
  // Called by assembly before a run and whenever time jumps (e.g. on restart) so that a
  // moving component can re-anchor to time t. Default: nothing.
  virtual void reset_to_time(double /*t*/) {}

  // DOFs this component is likely to couple to at its next coupling changes (a contact
  // moving along deck rails: the DOFs of the pieces ahead), beside dofs(). Whenever the
  // assembler rebuilds its pattern it also reserves a dense block over dofs() and these
  // (rows F_v, columns q and v), left as explicit zeros, so that a later change into them
  // fits the pattern and costs neither a rebuild nor a new symbolic factorisation. Only
  // the pattern sees them; the component's local rows and columns stay dofs(). Default:
  // none.
  virtual void anticipated_dofs(std::vector<DofId>& /*out*/) const {}

  std::uint64_t coupling_version() const { return coupling_version_; }
  // True once after the component called request_restart() (read and cleared by assembly).
  bool take_restart_request() {
    const bool r = restart_requested_;
    restart_requested_ = false;
    return r;
  }
  // False for a component that only keeps history from accepted steps and contributes no
  // residual rows, Jacobian entries or roots (a moving rail window's own component, which
  // reads many DOFs): assembly then never evaluates it and allocates no local matrix for
  // it; it still gets accept_step and reset_to_time. Default: true.
  virtual bool evaluates() const { return true; }

 protected:
  Component(std::vector<DofId> dofs, int num_internal)
      : dofs_(std::move(dofs)), num_internal_(num_internal) {}

  // Replace the DOF list (same count or not); the assembler rebuilds its maps.
  void set_dofs(std::vector<DofId> dofs) {
    dofs_ = std::move(dofs);
    ++coupling_version_;
  }

  // From accept_step only: the component's law changed discontinuously (a switch of
  // model), so a multistep integrator must restart there (IdaIntegrator re-initialises with
  // consistent y'; a one-step method needs nothing).
  void request_restart() { restart_requested_ = true; }

  virtual EvalStatus DoResidual(const LocalState& s, LocalVector r) const = 0;
  virtual EvalStatus DoJacobian(const LocalState& s, double cj, LocalMatrix J) const = 0;

 private:
  // The size checks of residual, residual_on_zeroed and jacobian (std::logic_error naming the
  // component), inline: they run for every component on every residual and Jacobian.
  void check_state_sizes(const LocalState& s) const {
    const auto n = static_cast<std::size_t>(num_dofs());
    if (s.q.size() != n || s.v.size() != n || s.z.size() != static_cast<std::size_t>(num_internal_)) [[unlikely]]
      fail_arguments("local state has the wrong size");
  }
  void check_residual_arguments(const LocalState& s, Eigen::Index rows) const {
    check_state_sizes(s);
    if (rows != num_rows()) [[unlikely]]
      fail_arguments("local residual has the wrong size");
  }
  [[noreturn]] void fail_arguments(const char* what) const;
  bool restart_requested_ = false;
  bool default_accept_step_ran_ = false;
  std::vector<DofId> dofs_;
  int num_internal_ = 0;
  std::uint64_t coupling_version_ = 0;
  std::string name_;
};

}  // namespace railquake
