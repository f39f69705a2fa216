#include "reduced_klu.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <klu.h>
#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "sundials_support.h"

namespace railquake::detail {

static_assert(sizeof(SuiteSparse_long) == sizeof(Assembler::Index), "KLU's long index must be the assembler's");

namespace {
// KLU takes non-const index arrays (it does not write them).
SuiteSparse_long* klu_index(const std::vector<Assembler::Index>& v) {
  return reinterpret_cast<SuiteSparse_long*>(const_cast<Assembler::Index*>(v.data()));
}
// Below this reciprocal condition estimate after a refactorisation with the old pivots, the
// matrix is factorised again with pivoting (the threshold SUNDIALS' own KLU module uses:
// the unit round-off to the power 2/3).
const double kMinRcond = std::pow(2.220446049250313e-16, 2.0 / 3.0);
}  // namespace

struct ReducedKlu::Impl {
  const Assembler* assembler = nullptr;
  std::unique_ptr<ReducedJacobian> reduced;
  std::uint64_t generation = 0;
  bool have_pattern = false;
  klu_l_common common{};
  klu_l_symbolic* symbolic = nullptr;
  klu_l_numeric* numeric = nullptr;
  std::vector<double> values;  // reduced matrix, CSC
  std::vector<double> rhs;     // reduced right-hand side, then solution
  double cj = 1.0;             // of the matrix the next setup factorises
  double cj_factored = 1.0;    // of the factorised one (the solve's elimination uses it)
  ReducedKluCounters counters;
  long last_flag = 0;

  Impl() { klu_l_defaults(&common); common.ordering = 0; /* AMD */ }
  ~Impl() { free_factors(); }
  void free_factors() {
    if (numeric) klu_l_free_numeric(&numeric, &common);
    if (symbolic) klu_l_free_symbolic(&symbolic, &common);
  }

  int setup(SUNMatrix A) {
    const Assembler& a = *assembler;
    if (SM_NNZ_S(A) < a.nnz() || SM_COLUMNS_S(A) != a.size()) return last_flag = -1;
    if (!have_pattern || generation != a.pattern_generation()) {
      if (!reduced) reduced = std::make_unique<ReducedJacobian>(a);
      else reduced->rebuild(a);
      generation = a.pattern_generation();
      have_pattern = true;
      free_factors();
      values.assign(reduced->row_index().size(), 0.0);
      rhs.assign(static_cast<std::size_t>(reduced->size()), 0.0);
      symbolic = klu_l_analyze(reduced->size(), klu_index(reduced->col_ptr()), klu_index(reduced->row_index()),
                               &common);
      ++counters.analyses;
      if (!symbolic) {
        have_pattern = false;  // analyse again at the next setup
        return last_flag = -2;
      }
    }
    const std::span<const double> full(SM_DATA_S(A), static_cast<std::size_t>(a.nnz()));
    reduced->reduce(full, cj, 1.0, values);
    SuiteSparse_long* cp = klu_index(reduced->col_ptr());
    SuiteSparse_long* ri = klu_index(reduced->row_index());
    if (numeric) {
      ++counters.refactorisations;
      const bool ok = klu_l_refactor(cp, ri, values.data(), symbolic, numeric, &common) &&
                      klu_l_rcond(symbolic, numeric, &common);
      if (!ok || !(common.rcond >= kMinRcond)) klu_l_free_numeric(&numeric, &common);
    }
    if (!numeric) {
      ++counters.factorisations;
      numeric = klu_l_factor(cp, ri, values.data(), symbolic, &common);
      // A singular matrix: IDA cuts the step and tries again (recoverable).
      if (!numeric) return last_flag = 1;
    }
    cj_factored = cj;
    return last_flag = 0;
  }

  int solve(SUNMatrix A, N_Vector x, N_Vector b) {
    const Assembler& a = *assembler;
    const int nd = a.num_dofs();
    const Assembler::Index n = a.size();
    const double* bb = N_VGetArrayPointer(b);
    double* xx = N_VGetArrayPointer(x);
    for (Assembler::Index i = nd; i < n; ++i) rhs[static_cast<std::size_t>(reduced->reduced_row(i))] = bb[i];
    if (!numeric) return last_flag = -3;  // no factorisation (IDA calls setup first)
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
        const Assembler::Index r = reduced->reduced_row(ri[k]);
        if (r >= 0) rhs[static_cast<std::size_t>(r)] += jv[k] * bq;
      }
    }
    if (!klu_l_solve(symbolic, numeric, reduced->size(), 1, rhs.data(), &common)) return last_flag = -4;
    for (Assembler::Index k = 0; k < reduced->size(); ++k) xx[reduced->full_unknown(k)] = rhs[static_cast<std::size_t>(k)];
    for (DofId d = 0; d < nd; ++d) xx[a.v_index(d)] = cj_factored * xx[a.q_index(d)] - bb[a.q_index(d)];
    return last_flag = 0;
  }
};

namespace {

ReducedKlu::Impl& impl(SUNLinearSolver s) { return *static_cast<ReducedKlu::Impl*>(s->content); }

SUNLinearSolver_Type get_type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID get_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int initialize(SUNLinearSolver) { return SUNLS_SUCCESS; }
int setup(SUNLinearSolver s, SUNMatrix A) {
  const int f = impl(s).setup(A);
  return f < 0 ? SUNLS_PACKAGE_FAIL_UNREC : (f > 0 ? SUNLS_PACKAGE_FAIL_REC : SUNLS_SUCCESS);
}
int solve(SUNLinearSolver s, SUNMatrix A, N_Vector x, N_Vector b, realtype) {
  return impl(s).solve(A, x, b) == 0 ? SUNLS_SUCCESS : SUNLS_PACKAGE_FAIL_UNREC;
}
sunindextype last_flag(SUNLinearSolver s) { return impl(s).last_flag; }
// Freed by ReducedKlu, never by the integrator.
int free_op(SUNLinearSolver) { return SUNLS_SUCCESS; }

}  // namespace

ReducedKlu::ReducedKlu(const Assembler& a, SUNContext ctx) : impl_(std::make_unique<Impl>()) {
  impl_->assembler = &a;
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
const ReducedKluCounters& ReducedKlu::counters() const { return impl_->counters; }

}  // namespace railquake::detail
