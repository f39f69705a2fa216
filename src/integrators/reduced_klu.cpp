#include "reduced_klu.h"

#include <memory>
#include <stdexcept>
#include <vector>

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "sundials_support.h"

namespace railquake::detail {

// The reduced matrix (ReducedJacobian) factorised by SUNDIALS' KLU on it (LinearSystem, AMD):
// the pair Newmark uses.
struct ReducedKlu::Impl {
  const Assembler* assembler = nullptr;
  ReducedJacobian reduced;
  LinearSystem system;
  bool have_pattern = false;  // the system holds the reduced pattern
  std::vector<double> values;  // reduced matrix, CSC
  std::vector<double> rhs, solution;
  bool factored = false;
  double cj = 1.0;           // of the matrix the next setup factorises
  double cj_factored = 1.0;  // of the factorised one (the solve's elimination uses it)
  long last_flag = 0;

  Impl(const Assembler& a, SUNContext ctx)
      : assembler(&a), reduced(a), system(LinearSolverKind::klu, a.size() - a.num_dofs(), ctx),
        rhs(static_cast<std::size_t>(a.size() - a.num_dofs())), solution(rhs.size()) {}

  int setup(SUNMatrix A) {
    const Assembler& a = *assembler;
    if (SM_NNZ_S(A) < a.nnz() || SM_COLUMNS_S(A) != a.size()) return last_flag = SUNLS_ILL_INPUT;
    if (reduced.generation() != a.pattern_generation()) {
      reduced.rebuild(a);
      have_pattern = false;
    }
    if (!have_pattern) {  // the first setup, or a new pattern: analysed at the setup below
      system.set_pattern(reduced.col_ptr(), reduced.row_index());
      values.assign(reduced.row_index().size(), 0.0);
      have_pattern = true;
    }
    reduced.reduce(std::span<const double>(SM_DATA_S(A), static_cast<std::size_t>(a.nnz())), cj, 1.0, values);
    system.set_values(values);
    // SUNDIALS' KLU: refactorisation with the old pivots, again with pivoting when its
    // condition estimate falls too low; > 0 (singular) is recoverable for IDA.
    last_flag = system.setup();
    factored = last_flag == SUNLS_SUCCESS;
    cj_factored = cj;
    return static_cast<int>(last_flag);
  }

  int solve(SUNMatrix A, N_Vector x, N_Vector b) {
    if (!factored) return last_flag = SUNLS_PACKAGE_FAIL_UNREC;  // IDA calls setup first
    const Assembler& a = *assembler;
    const int nd = a.num_dofs();
    const Assembler::Index n = a.size();
    const double* bb = N_VGetArrayPointer(b);
    double* xx = N_VGetArrayPointer(x);
    for (Assembler::Index i = nd; i < n; ++i) rhs[static_cast<std::size_t>(reduced.reduced_row(i))] = bb[i];
    // + J[:, v] b_q on the F_v and F_z rows, from the matrix's own pattern: the assembler's
    // may have changed since the setup (a coupling change on an accepted step) while IDA
    // still iterates on the factorised matrix.
    const sunindextype* cp = SM_INDEXPTRS_S(A);
    const sunindextype* ri = SM_INDEXVALS_S(A);
    const double* jv = SM_DATA_S(A);
    for (DofId d = 0; d < nd; ++d) {
      const double bq = bb[a.q_index(d)];
      if (bq == 0.0) continue;
      const Assembler::Index j = a.v_index(d);
      for (Assembler::Index k = cp[j]; k < cp[j + 1]; ++k) {
        const Assembler::Index r = reduced.reduced_row(ri[k]);
        if (r >= 0) rhs[static_cast<std::size_t>(r)] += jv[k] * bq;
      }
    }
    last_flag = system.solve(rhs, solution);
    if (last_flag != SUNLS_SUCCESS) return static_cast<int>(last_flag);
    for (Assembler::Index k = 0; k < reduced.size(); ++k) xx[reduced.full_unknown(k)] = solution[static_cast<std::size_t>(k)];
    for (DofId d = 0; d < nd; ++d) xx[a.v_index(d)] = cj_factored * xx[a.q_index(d)] - bb[a.q_index(d)];
    return SUNLS_SUCCESS;
  }
};

namespace {

ReducedKlu::Impl& impl(SUNLinearSolver s) { return *static_cast<ReducedKlu::Impl*>(s->content); }

SUNLinearSolver_Type get_type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID get_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int initialize(SUNLinearSolver) { return SUNLS_SUCCESS; }
int setup(SUNLinearSolver s, SUNMatrix A) { return impl(s).setup(A); }
int solve(SUNLinearSolver s, SUNMatrix A, N_Vector x, N_Vector b, realtype) { return impl(s).solve(A, x, b); }
sunindextype last_flag(SUNLinearSolver s) { return impl(s).last_flag; }
// Freed by ReducedKlu, never by the integrator.
int free_op(SUNLinearSolver) { return SUNLS_SUCCESS; }

}  // namespace

ReducedKlu::ReducedKlu(const Assembler& a, SUNContext ctx) {
  try {
    impl_ = std::make_unique<Impl>(a, ctx);
  } catch (const std::runtime_error&) {
    return;  // SUNDIALS could not make the KLU solver: get() is null
  }
  ls_ = SUNLinSolNewEmpty(ctx);
  if (!ls_) return;
  ls_->content = impl_.get();
  ls_->ops->gettype = get_type;
  ls_->ops->getid = get_id;
  ls_->ops->initialize = initialize;
  ls_->ops->setup = setup;
  ls_->ops->solve = solve;
  ls_->ops->lastflag = last_flag;
  ls_->ops->free = free_op;
}

ReducedKlu::~ReducedKlu() {
  if (ls_) {
    ls_->content = nullptr;
    SUNLinSolFreeEmpty(ls_);
  }
}

void ReducedKlu::set_cj(double cj) { impl_->cj = cj; }

}  // namespace railquake::detail
