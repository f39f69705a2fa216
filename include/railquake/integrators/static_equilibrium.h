// Static equilibrium of an assembled system with KINSOL (Newton, line search optional)
// and KLU: solves F_v(t, q, v = 0, z, v' = 0, z' = 0) = 0 and F_z(...) = 0 for q and z,
// with the same assembled Jacobian (cj = 0). Used to start a run from rest under gravity
// (wheel loads, spring preloads, Hertz deflection).
#pragma once

#include <string>

#include "railquake/integrators/linear_solver.h"
#include "railquake/integrators/run_summary.h"
#include "railquake/system/assembler.h"

namespace railquake {

struct StaticOptions {
  double time = 0.0;              // t at which loads are evaluated
  // KINSOL fnormtol on max |F| [N]. Must sit above the residual's round-off, about
  // 1e-16 x the largest internal force term (1e5 N on a rail: 1e-11 N).
  double function_tolerance = 1e-6;
  double step_tolerance = 1e-14;      // KINSOL scsteptol
  int max_iterations = 200;
  bool line_search = true;
  // Added to the diagonal of the Newton matrix on the displacement unknowns [N/m], 0 = off.
  // It changes the Newton direction, not the residual, so a converged solution is still an
  // exact equilibrium. It is for systems with a null space that gravity leaves unloaded:
  // a car standing still has no lateral stiffness from creep (creep is a rate law), so its
  // lateral position is not determined and the plain Newton matrix is singular. 1 N/m
  // against suspension stiffnesses of 1e5-1e9 N/m leaves the other directions unchanged.
  double jacobian_shift = 0.0;
  LinearSolverKind linear_solver = LinearSolverKind::klu;
  bool IsValid(std::string* error) const;
};

// y: initial guess on entry (v entries ignored, set to 0), solution on return; yp is set
// to the consistent derivative of a state at rest (all zero).
RunSummary solve_static_equilibrium(Assembler& assembler, const StaticOptions& options,
                                    std::span<double> y, std::span<double> yp);

}  // namespace railquake
