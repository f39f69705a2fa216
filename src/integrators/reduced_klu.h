// Internal: a SUNDIALS linear solver for IDA's Newton systems that eliminates the
// kinematic rows before factorising.
//
// The assembled residual has F_q = q' - v on its first num_dofs rows (Assembler::residual),
// so every Newton matrix J = dF/dy + cj dF/dy' has exactly cj on (q_d, q_d) and -1 on
// (q_d, v_d) in those rows and nothing else. With b = [b_q, b_v, b_z], the q rows give
// dv = cj dq - b_q; put into the F_v and F_z rows:
//   (J[:, q] + cj J[:, v]) dq + J[:, z] dz = b_{v,z} + J[:, v] b_q          (rows v, z)
// a system of num_dofs + num_internal unknowns (the matrix is ReducedJacobian with s = cj,
// the one Newmark factorises) instead of 2 num_dofs + num_internal. SUNDIALS' KLU (AMD
// ordering, LinearSystem: the pair Newmark uses) factorises it; a later setup on the same
// pattern refactorises with the same pivots unless KLU's condition estimate falls too low.
// The solution is the same as the full system's up to round-off (tests/linear_solver_test.cpp,
// LinearSolver.Reduced*).
#pragma once

#include <memory>

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

#include "railquake/system/assembler.h"

namespace railquake::detail {

class ReducedKlu {
 public:
  // The assembler's pattern must be the matrix's at every setup (ida.cpp writes it).
  ReducedKlu(const Assembler& a, SUNContext ctx);
  ~ReducedKlu();
  ReducedKlu(const ReducedKlu&) = delete;
  ReducedKlu& operator=(const ReducedKlu&) = delete;

  // Null if it could not be made. Owned here: IDA must not free it (SUNLinSolFree is not
  // called on it by IDA; ReducedKlu frees it).
  SUNLinearSolver get() const { return ls_; }
  // The cj of the matrix the next setup factorises (set by the Jacobian function).
  void set_cj(double cj);

  struct Impl;

 private:
  SUNLinearSolver ls_ = nullptr;
  std::unique_ptr<Impl> impl_;
};

}  // namespace railquake::detail
