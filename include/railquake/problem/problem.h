// A railquake problem as a numerical-methods researcher takes it (benchmarks/problems/
// README.md): the residual form F(t, y, y') = 0 of numerics.md with its consistent initial
// values, its iteration matrix in CSC form, its root functions and the accepted-step call
// that components with history need, and named observables, so that an integrator written
// anywhere (the C API, include/railquake/c/railquake.h; the Python module `railquake`) can
// solve it, and the built-in integrators can be run on it for comparison.
//
// A problem opens from
//   - a model file (a path ending in .yaml or .yml with a top-level `name:`; models/README.md),
//   - a catalogue entry file (`problem:` at the top: benchmarks/problems/README.md; the
//     coupled sub case of the model line is one), or
//   - a catalogue name: the folder benchmarks/problems/<name>/ (model.yaml or problem.yaml in
//     it), found under $RAILQUAKE_PROBLEMS, else the catalogue this library was built with.
//
// The consistent initial values: y0 from the model's static start (as `railquake run`), y'0
// solved from F(t0, y0, y'0) = 0 for the differential components and the algebraic
// components of y0 likewise (a Newton iteration on the mixed matrix, IDACalcIC's
// YA_YDP_INIT), checked: |F| <= 1e-8 (1 + |F_scale|) or a ProblemError.
//
// History. Components with history (tri-linear supports, post-derailment switches, coupling
// changes) change only in accept_step, which the caller makes once after every step it
// accepts; its effects (a restart requested, the pattern changed) are returned. reset()
// rebuilds the problem to its state at t0 (history cleared). solve() integrates a fresh
// copy, so it never sees the caller's history, and the caller's copy is not touched.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "railquake/integrators/integrator_choice.h"
#include "railquake/integrators/run_summary.h"
#include "railquake/system/component.h"

namespace railquake {

class Assembler;

// Every error of the problem interface: a file that does not open or parse (the message has
// file:line:column), a wrong size, a non-finite input, an option that does not exist or
// is out of range. code() says which kind.
class ProblemError : public std::runtime_error {
 public:
  // recoverable: a component rejected the state (past a physical limit: a contact
  // compressed beyond its range); an integrator should retry with a shorter step.
  enum class Code { bad_input = 1, bad_argument = 2, not_available = 3, evaluation_failed = 4, recoverable = 5 };
  ProblemError(Code code, const std::string& message) : std::runtime_error(message), code_(code) {}
  Code code() const { return code_; }

 private:
  Code code_;
};

// What an accepted step did beyond recording history.
struct StepEffects {
  bool restart = false;          // a component switched its law: restart the integrator
  bool pattern_changed = false;  // the Jacobian's CSC pattern changed (a new epoch)
};

// The built-in integrators' run on the problem: output times (the problem's output grid,
// or the interval asked for), the state and the observables at each, and the summary.
struct ProblemSolution {
  std::vector<double> t;
  std::vector<std::vector<double>> y;            // per output time, size n
  std::vector<std::vector<double>> observables;  // per output time, per observable
  RunSummary summary;
};

// How to run the built-in integrators: the method, its options by name (IdaOptions and
// NewmarkOptions fields: rtol, atol, max_order, max_step, initial_step, min_step,
// max_steps, stall_steps, stall_advance, event_location, step, beta, gamma, hht_alpha,
// modified_newton, max_halvings, max_iterations, force_tolerance, displacement_tolerance,
// t_end, output_interval).
// "hht" is Newmark with hht_alpha = -0.05 unless set. A name that is no option, or one of
// the other method's, is a ProblemError (bad_argument).
struct SolveRequest {
  std::string integrator = "ida";  // ida | newmark | hht
  std::vector<std::pair<std::string, double>> options;
};

class Problem {
 public:
  using Index = std::int64_t;

  // ProblemError (bad_input) with the file's message when the path or name does not open.
  static Problem open(const std::string& path_or_name);
  // The folder a catalogue name is looked up in: $RAILQUAKE_PROBLEMS, else the built-in one.
  static std::string catalogue_dir();
  // The names of the catalogue's problems (its folders with a model.yaml or problem.yaml).
  static std::vector<std::string> catalogue();

  Problem(Problem&&) noexcept;
  Problem& operator=(Problem&&) noexcept;
  ~Problem();

  const std::string& name() const;
  const std::string& source() const;  // the file it was built from
  Index size() const;
  double t0() const;
  double t_end() const;
  std::span<const double> y0() const;
  std::span<const double> yp0() const;
  // 1 differential, 0 algebraic, per component of y.
  std::span<const double> ids() const;

  // F(t, y, y'); sizes n. The status is the components' (recoverable: a state past a
  // physical limit, the step should be retried shorter). ProblemError (bad_argument) for a
  // wrong size or a non-finite t, y or y'.
  EvalStatus residual(double t, std::span<const double> y, std::span<const double> yp, std::span<double> F);
  // dF/dy + cj dF/dy' in the current CSC pattern: values of size nnz().
  EvalStatus jacobian(double t, std::span<const double> y, std::span<const double> yp, double cj,
                      std::span<double> values);
  const std::vector<Index>& col_ptr() const;
  const std::vector<Index>& row_index() const;
  Index nnz() const;
  // Changes (grows) whenever the pattern does: values of an older epoch do not fit.
  std::uint64_t pattern_epoch() const;

  int num_roots() const;
  void roots(double t, std::span<const double> y, std::span<const double> yp, std::span<double> g);
  StepEffects accept_step(double t, std::span<const double> y, std::span<const double> yp);
  // Back to t0: the problem rebuilt (history cleared).
  void reset();

  const std::vector<std::string>& observable_names() const;
  void observe(double t, std::span<const double> y, std::span<const double> yp, std::span<double> values);

  // The explicit form, where dF/dy' is nonsingular (no algebraic component, else
  // ProblemError not_available): y' solved from F(t, y, y') = 0 by Newton on y' (F is
  // linear in y' for every component here: one step, a second one to check), and
  // dy'/dy = -(dF/dy')^-1 dF/dy (dense, column-major n x n).
  void rhs(double t, std::span<const double> y, std::span<double> yp);
  void rhs_jacobian(double t, std::span<const double> y, Eigen::MatrixXd& J);

  // Runs a built-in integrator on a fresh copy of the problem from (t0, y0, y'0).
  ProblemSolution solve(const SolveRequest& request) const;
  // The options solve() would use for the request (the problem's own integrator section
  // with the request's options applied and t_start/t_end set), validated: ProblemError.
  IntegratorOptions integrator_options(const SolveRequest& request) const;

  Assembler& assembler();

  struct Instance;     // the built system with its assembler and start (problem.cpp)
  struct MassFactor;   // the explicit form's factorised dF/dy' (problem.cpp)
  using Builder = std::function<std::unique_ptr<Instance>()>;

 private:
  Problem(std::string name, std::string source, Builder build);
  void check_sizes(double t, std::span<const double> y, std::span<const double> yp, const char* what) const;

  std::string name_, source_;
  Builder build_;
  std::unique_ptr<Instance> instance_;
  std::unique_ptr<MassFactor> mass_;
};

}  // namespace railquake
