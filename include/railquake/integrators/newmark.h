// Newmark-beta time stepping with Newton iterations on the SAME assembled residual and
// Jacobian as IDA (no physics of its own), KLU (or dense) for the linear solves.
//
// Convention (Newmark 1959; Hughes, The Finite Element Method, ch. 9):
//   q_{n+1} = q_n + h v_n + h^2 [ (1/2 - beta) a_n + beta a_{n+1} ]
//   v_{n+1} = v_n + h [ (1 - gamma) a_n + gamma a_{n+1} ]
// beta = 1/4, gamma = 1/2 (average acceleration, unconditionally stable, no numerical
// damping) by default. Internal variables use z_{n+1} = z_n + h[(1-gamma) z'_n + gamma z'_{n+1}].
//
// HHT-alpha (Hilber, Hughes, Taylor 1977) with alpha in [-1/3, 0] (Hughes' sign: alpha <= 0
// adds numerical damping): the residual is evaluated at t_{n+1+alpha} with the state
// (1+alpha) x_{n+1} - alpha x_n for q, v, z, and the inertia at a_{n+1}; beta and gamma are
// then set to (1-alpha)^2/4 and 1/2 - alpha unless given.
//
// Each step: Newton on the unknowns [q_{n+1}, z_{n+1}] until the unbalanced force
// ||[F_v, F_z]||_inf <= force_tolerance, or the Newton correction ||du||_inf <=
// displacement_tolerance (0 turns that second criterion off).
// A step whose Newton iteration does not converge is never accepted: it is halved (up to
// max_halvings) or the run ends with solver_failure.
#pragma once

#include <optional>
#include <string>

#include "railquake/integrators/linear_solver.h"
#include "railquake/integrators/observer.h"
#include "railquake/integrators/run_summary.h"
#include "railquake/system/assembler.h"

namespace railquake {

struct NewmarkOptions {
  double t_start = 0.0;
  double t_end = 1.0;
  double step = 1e-3;             // > 0
  double output_interval = 1e-3;  // > 0
  std::optional<double> beta;     // default 1/4 (or HHT's)
  std::optional<double> gamma;    // default 1/2 (or HHT's)
  double hht_alpha = 0.0;         // in [-1/3, 0]
  double force_tolerance = 1e-6;        // [N] on ||F_v||_inf (and F_z rows)
  double displacement_tolerance = 1e-13;  // [m or rad] on ||du||_inf; 0 = off
  int max_iterations = 20;
  // Modified Newton: refactor only when an iteration stalls or a new step size is used.
  bool modified_newton = false;
  int max_halvings = 0;           // 0 = fixed step (the paper's method)
  LinearSolverKind linear_solver = LinearSolverKind::klu;

  double beta_value() const;
  double gamma_value() const;
  bool IsValid(std::string* error) const;
};

class NewmarkIntegrator {
 public:
  explicit NewmarkIntegrator(NewmarkOptions options) : options_(std::move(options)) {}
  // y, yp: initial state and its derivative (y' = [v, a, z']); a consistent a_0 is solved
  // from the residual at t_start before the first step.
  RunSummary run(Assembler& assembler, std::span<double> y, std::span<double> yp,
                 Observer* observer = nullptr) const;
  const NewmarkOptions& options() const { return options_; }

 private:
  NewmarkOptions options_;
};

}  // namespace railquake
