#include "sundials_support.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

namespace railquake::detail {

SunContext::SunContext() {
  if (SUNContext_Create(nullptr, &ctx_) != 0) throw std::runtime_error("SUNContext_Create failed");
}
SunContext::~SunContext() { SUNContext_Free(&ctx_); }

std::ptrdiff_t largest_weighted_entry(std::span<const double> a, std::span<const double> w,
                                      std::span<const double> mask) {
  if (a.size() != w.size() || (!mask.empty() && mask.size() != a.size())) return -1;
  std::ptrdiff_t lead = -1;
  double best = -1.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!mask.empty() && mask[i] == 0.0) continue;
    const double x = std::abs(a[i] * w[i]);
    if (x > best) {
      best = x;
      lead = static_cast<std::ptrdiff_t>(i);
    }
  }
  return lead;
}

NVectorPtr make_vector(std::span<const double> values, SUNContext ctx) {
  NVectorPtr v(N_VNew_Serial(static_cast<sunindextype>(values.size()), ctx));
  if (!v) throw std::runtime_error("N_VNew_Serial failed");
  std::copy(values.begin(), values.end(), N_VGetArrayPointer(v.get()));
  return v;
}

std::string take_flag_name(char* name) {
  if (!name) return "unknown flag";
  std::string s(name);
  free(name);
  return s;
}

void write_pattern(SUNMatrix A, const std::vector<Assembler::Index>& col_ptr,
                   const std::vector<Assembler::Index>& row_index) {
  const auto nnz = static_cast<sunindextype>(row_index.size());
  if (SM_NNZ_S(A) != nnz && SUNSparseMatrix_Reallocate(A, std::max<sunindextype>(nnz, 1)) != 0)
    throw std::runtime_error("SUNSparseMatrix_Reallocate failed");
  std::copy(col_ptr.begin(), col_ptr.end(), SM_INDEXPTRS_S(A));
  std::copy(row_index.begin(), row_index.end(), SM_INDEXVALS_S(A));
}

void scatter_csc_to_dense(SUNMatrix A, const std::vector<Assembler::Index>& col_ptr,
                          const std::vector<Assembler::Index>& row_index,
                          std::span<const double> values) {
  const auto n = static_cast<Assembler::Index>(col_ptr.size()) - 1;
  for (Assembler::Index j = 0; j < n; ++j)
    for (Assembler::Index k = col_ptr[j]; k < col_ptr[j + 1]; ++k)
      SM_ELEMENT_D(A, row_index[k], j) = values[k];
}

SUNLinearSolver make_klu(N_Vector x, SUNMatrix A, SUNContext ctx) {
  SUNLinearSolver ls = SUNLinSol_KLU(x, A, ctx);
  if (ls && SUNLinSol_KLUSetOrdering(ls, 0) != SUNLS_SUCCESS) {  // 0 = AMD
    SUNLinSolFree(ls);
    return nullptr;
  }
  return ls;
}

LinearSystem::LinearSystem(LinearSolverKind kind, Assembler::Index n, SUNContext ctx)
    : kind_(kind), n_(n), ctx_(ctx) {
  std::vector<double> zeros(static_cast<std::size_t>(n), 0.0);
  b_ = make_vector(zeros, ctx);
  x_ = make_vector(zeros, ctx);
  if (kind == LinearSolverKind::klu) {
    A_.reset(SUNSparseMatrix(n, n, std::max<sunindextype>(n, 1), CSC_MAT, ctx));
    LS_.reset(make_klu(x_.get(), A_.get(), ctx));
  } else {
    A_.reset(SUNDenseMatrix(n, n, ctx));
    LS_.reset(SUNLinSol_Dense(x_.get(), A_.get(), ctx));
  }
  if (!A_ || !LS_) throw std::runtime_error("could not create the linear solver");
  if (SUNLinSolInitialize(LS_.get()) != 0) throw std::runtime_error("SUNLinSolInitialize failed");
}

void LinearSystem::set_pattern(const std::vector<Assembler::Index>& col_ptr,
                               const std::vector<Assembler::Index>& row_index) {
  col_ptr_ = col_ptr;
  row_index_ = row_index;
  pattern_changed_ = true;
  if (kind_ == LinearSolverKind::klu) {
    write_pattern(A_.get(), col_ptr_, row_index_);
    SUNLinSol_KLUReInit(LS_.get(), A_.get(), static_cast<sunindextype>(row_index_.size()),
                        SUNKLU_REINIT_PARTIAL);
  }
}

void LinearSystem::set_values(std::span<const double> v) {
  if (kind_ == LinearSolverKind::klu) {
    std::copy(v.begin(), v.end(), SM_DATA_S(A_.get()));
    return;
  }
  SUNMatZero(A_.get());
  scatter_csc_to_dense(A_.get(), col_ptr_, row_index_, v);
}

int LinearSystem::setup() { return SUNLinSolSetup(LS_.get(), A_.get()); }

int LinearSystem::solve(std::span<const double> b, std::span<double> x) {
  std::copy(b.begin(), b.end(), N_VGetArrayPointer(b_.get()));
  const int flag = SUNLinSolSolve(LS_.get(), A_.get(), x_.get(), b_.get(), 0.0);
  const double* xs = N_VGetArrayPointer(x_.get());
  std::copy(xs, xs + n_, x.begin());
  return flag;
}

void ReducedJacobian::rebuild(const Assembler& a) {
  using Index = Assembler::Index;
  const Index n = a.size();
  const int nd = a.num_dofs();
  m_ = n - nd;
  nd_ = nd;
  row_map_.assign(n, -1);
  std::vector<Index> col_map(n, -1);
  std::vector<char> col_is_v(n, 0);
  unknown_map_.assign(m_, -1);
  for (DofId d = 0; d < nd; ++d) {
    row_map_[a.v_index(d)] = d;      // F_v rows -> reduced rows 0..nd-1
    col_map[a.q_index(d)] = d;       // q columns
    col_map[a.v_index(d)] = d;       // v columns fold onto q (times s)
    col_is_v[a.v_index(d)] = 1;
    unknown_map_[d] = a.q_index(d);
  }
  for (Index k = 2 * nd; k < n; ++k) {
    row_map_[k] = k - nd;
    col_map[k] = k - nd;
    unknown_map_[k - nd] = k;
  }
  const auto& cp = a.col_ptr();
  const auto& ri = a.row_index();
  std::vector<std::pair<Index, Index>> entries;  // (col, row) reduced
  for (Index j = 0; j < n; ++j)
    for (Index k = cp[j]; k < cp[j + 1]; ++k)
      if (row_map_[ri[k]] >= 0 && col_map[j] >= 0) entries.emplace_back(col_map[j], row_map_[ri[k]]);
  for (Index k = 0; k < m_; ++k) entries.emplace_back(k, k);  // the diagonal, always (shifts)
  std::sort(entries.begin(), entries.end());
  entries.erase(std::unique(entries.begin(), entries.end()), entries.end());
  col_ptr_.assign(m_ + 1, 0);
  row_index_.resize(entries.size());
  for (std::size_t k = 0; k < entries.size(); ++k) {
    ++col_ptr_[entries[k].first + 1];
    row_index_[k] = entries[k].second;
  }
  for (Index j = 0; j < m_; ++j) col_ptr_[j + 1] += col_ptr_[j];
  target_.assign(ri.size(), -1);
  is_v_column_.assign(ri.size(), 0);
  for (Index j = 0; j < n; ++j)
    for (Index k = cp[j]; k < cp[j + 1]; ++k) {
      const Index r = row_map_[ri[k]], c = col_map[j];
      if (r < 0 || c < 0) continue;
      auto first = row_index_.begin() + col_ptr_[c], last = row_index_.begin() + col_ptr_[c + 1];
      target_[k] = static_cast<Index>(std::lower_bound(first, last, r) - row_index_.begin());
      is_v_column_[k] = col_is_v[j];
    }
  diagonal_.resize(m_);
  for (Index j = 0; j < m_; ++j) {
    auto first = row_index_.begin() + col_ptr_[j], last = row_index_.begin() + col_ptr_[j + 1];
    diagonal_[j] = static_cast<Index>(std::lower_bound(first, last, j) - row_index_.begin());
  }
  generation_ = a.pattern_generation();
}

void ReducedJacobian::reduce(std::span<const double> full, double s, double weight,
                             std::span<double> out, double shift) const {
  std::fill(out.begin(), out.end(), 0.0);
  if (shift != 0.0)
    for (Assembler::Index k = 0; k < nd_; ++k) out[diagonal_[k]] = shift;
  for (std::size_t k = 0; k < target_.size(); ++k) {
    if (target_[k] < 0) continue;
    out[target_[k]] += weight * (is_v_column_[k] ? s * full[k] : full[k]);
  }
}

}  // namespace railquake::detail
