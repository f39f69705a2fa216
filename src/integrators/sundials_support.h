// Internal: RAII for the SUNDIALS objects the integrators use, a linear system (KLU on
// SUNMatrix_Sparse, or dense LU on SUNMatrix_Dense) for the drivers that do their own
// Newton iterations (Newmark, KINSOL's Jacobian), and the reduction of the assembled
// Jacobian onto the unknowns [q, z] of a step or a static solve.
#pragma once

#include <cstddef>
#include <exception>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include "railquake/integrators/linear_solver.h"
#include "railquake/integrators/run_summary.h"
#include "railquake/system/assembler.h"

namespace railquake::detail {

static_assert(sizeof(sunindextype) == sizeof(Assembler::Index),
              "railquake needs SUNDIALS built with 64-bit indices");

class SunContext {
 public:
  SunContext();
  ~SunContext();
  SunContext(const SunContext&) = delete;
  SunContext& operator=(const SunContext&) = delete;
  operator SUNContext() const { return ctx_; }

 private:
  SUNContext ctx_ = nullptr;
};

struct NVectorDeleter { void operator()(_generic_N_Vector* v) const { if (v) N_VDestroy(v); } };
using NVectorPtr = std::unique_ptr<_generic_N_Vector, NVectorDeleter>;
NVectorPtr make_vector(std::span<const double> values, SUNContext ctx);

// SUNDIALS' KLU linear solver with AMD as its fill-reducing ordering (SUNDIALS' default is
// COLAMD). Measured on the coupled sub case's matrix (benchmarks/bench_step_cost.cpp,
// results/step_cost.csv: 660 unknowns, 10 604 entries): refactorisation 80 against 211 us,
// solve 15 against 19 us, analysis and factorisation after a pattern change 601 against
// 928 us. Null when SUNDIALS cannot make it.
SUNLinearSolver make_klu(N_Vector x, SUNMatrix A, SUNContext ctx);
inline std::span<double> data(N_Vector v) {
  return {N_VGetArrayPointer(v), static_cast<std::size_t>(N_VGetLength(v))};
}
// The index of the entry with the largest |a_i w_i|, the largest term of a weighted norm (a
// Newton correction or a local-error estimate in IDA's error weights), over the entries
// whose mask is non-zero (all of them with an empty mask); -1 when there is none or the
// sizes differ. IdaOptions::count_leaders.
std::ptrdiff_t largest_weighted_entry(std::span<const double> a, std::span<const double> w,
                                      std::span<const double> mask = {});

struct MatrixDeleter { void operator()(_generic_SUNMatrix* m) const { if (m) SUNMatDestroy(m); } };
using MatrixPtr = std::unique_ptr<_generic_SUNMatrix, MatrixDeleter>;
struct SolverDeleter {
  void operator()(_generic_SUNLinearSolver* s) const { if (s) SUNLinSolFree(s); }
};
using SolverPtr = std::unique_ptr<_generic_SUNLinearSolver, SolverDeleter>;

// Runs a SUNDIALS callback's body so that no exception unwinds through SUNDIALS' C frames:
// an exception is kept in `last_error` (its message, prefixed with where it was caught)
// and the callback returns -1, which IDA and KINSOL take as an unrecoverable failure.
template <class F>
int guarded_callback(const char* where, std::string& last_error, F&& body) noexcept {
  try {
    return body();
  } catch (const std::exception& e) {
    last_error = std::string("exception in the ") + where + ": " + e.what();
  } catch (...) {
    last_error = std::string("unknown exception in the ") + where;
  }
  return -1;
}

// The assembler's counters when a run starts; record() writes what the run added to them
// into its summary (the pattern and coupling counts only for a time integration: a static
// solve reports neither).
class AssemblerCounts {
 public:
  explicit AssemblerCounts(const Assembler& a)
      : residuals_(a.residual_evaluations()), rejected_(a.rejected_residuals()), jacobians_(a.jacobian_evaluations()),
        patterns_(a.pattern_rebuilds()), couplings_(a.coupling_changes()) {}
  void record(const Assembler& a, RunSummary& s, bool with_coupling = true) const {
    s.residual_evaluations = a.residual_evaluations() - residuals_;
    s.rejected_residuals = a.rejected_residuals() - rejected_;
    s.jacobian_evaluations = a.jacobian_evaluations() - jacobians_;
    if (!with_coupling) return;
    s.pattern_rebuilds = a.pattern_rebuilds() - patterns_;
    s.coupling_changes = a.coupling_changes() - couplings_;
  }

 private:
  std::int64_t residuals_, rejected_, jacobians_, patterns_, couplings_;
};

// The first SUNDIALS setter that failed (IDA_SUCCESS and KIN_SUCCESS are both 0): each
// setter's flag is passed through, the first non-zero one is kept with its name.
struct FirstFailedSetter {
  std::string name;
  int flag = 0;
  void operator()(int f, const char* setter) {
    if (f != 0 && name.empty()) {
      name = setter;
      flag = f;
    }
  }
  bool failed() const { return !name.empty(); }
};

// IDAGetReturnFlagName / KINGetReturnFlagName return a malloc'd string the caller owns:
// copy it and free it.
std::string take_flag_name(char* name);

// Writes a CSC pattern into a SUNMatrix_Sparse (reallocating if the nnz differs). Needed
// before every Jacobian fill inside IDA, whose linear solver layer zeroes the whole sparse
// matrix, index arrays included (SUNMatZero), before calling the Jacobian function.
void write_pattern(SUNMatrix A, const std::vector<Assembler::Index>& col_ptr,
                   const std::vector<Assembler::Index>& row_index);

// Writes CSC values into a dense SUNMatrix at their (row, column); entries outside the
// pattern are left as they are (zero after SUNMatZero).
void scatter_csc_to_dense(SUNMatrix A, const std::vector<Assembler::Index>& col_ptr,
                          const std::vector<Assembler::Index>& row_index,
                          std::span<const double> values);

// A square linear system with its own solver: fill the pattern and values, setup, solve.
class LinearSystem {
 public:
  LinearSystem(LinearSolverKind kind, Assembler::Index n, SUNContext ctx);
  LinearSolverKind kind() const { return kind_; }
  SUNMatrix matrix() const { return A_.get(); }
  SUNLinearSolver solver() const { return LS_.get(); }
  // Sparse: install a new pattern (symbolic analysis redone at the next setup).
  void set_pattern(const std::vector<Assembler::Index>& col_ptr,
                   const std::vector<Assembler::Index>& row_index);
  // Values in the pattern's order (sparse), or writes a CSC-ordered value array into the
  // dense matrix.
  void set_values(std::span<const double> csc_values);
  int setup();                                      // factorise; 0 on success
  int solve(std::span<const double> b, std::span<double> x);  // 0 on success

 private:
  LinearSolverKind kind_;
  Assembler::Index n_;
  SUNContext ctx_;
  MatrixPtr A_;
  SolverPtr LS_;
  NVectorPtr b_, x_;
  std::vector<Assembler::Index> col_ptr_, row_index_;
  bool pattern_changed_ = true;
};

// Maps the assembled Jacobian (size n, rows/cols in [q, v, z]) onto the reduced matrix of
// the unknowns u = [q, z] with rows [F_v, F_z]:
//   R = weight * ( J[:, q] + s J[:, v] , J[:, z] )
// (Newmark: s = gamma / (beta h); static solve: s = 0).
class ReducedJacobian {
 public:
  explicit ReducedJacobian(const Assembler& a) { rebuild(a); }
  void rebuild(const Assembler& a);
  std::uint64_t generation() const { return generation_; }
  Assembler::Index size() const { return m_; }
  const std::vector<Assembler::Index>& col_ptr() const { return col_ptr_; }
  const std::vector<Assembler::Index>& row_index() const { return row_index_; }
  // Reduced values from full Jacobian values; `shift` is added on the diagonal of the q
  // columns (a regularisation of the linear solve only, see StaticOptions::jacobian_shift).
  void reduce(std::span<const double> full, double s, double weight, std::span<double> out,
              double shift = 0.0) const;
  // Reduced index of a full row (F_v or F_z), or -1 for an F_q row.
  Assembler::Index reduced_row(Assembler::Index full_row) const { return row_map_[full_row]; }
  // Full index of the reduced unknown k (q or z entry of y).
  Assembler::Index full_unknown(Assembler::Index k) const { return unknown_map_[k]; }

 private:
  Assembler::Index m_ = 0;
  std::uint64_t generation_ = 0;
  std::vector<Assembler::Index> col_ptr_, row_index_;
  std::vector<Assembler::Index> row_map_, unknown_map_;
  std::vector<Assembler::Index> target_;  // per full nonzero: reduced position or -1
  std::vector<char> is_v_column_;         // per full nonzero
  std::vector<Assembler::Index> diagonal_;  // position of (k, k) in the reduced pattern
  Assembler::Index nd_ = 0;
};

}  // namespace railquake::detail
