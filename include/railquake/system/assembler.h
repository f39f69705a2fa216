// Assembly: the only place that knows global indices. It lays out the state
// y = [q (num_dofs), v (num_dofs), z (internal variables, component by component)],
// evaluates the global residual F(t, y, y') = 0 of numerics.md,
//   F_q = q' - v,   F_v = sum of component rows,   F_z = component rate laws,
// and its Jacobian J = dF/dy + cj dF/dy' in compressed sparse column form.
//
// The CSC pattern and every scatter map are built once. When a component's coupling changes
// (coupling_version(), checked in update_coupling()) its maps are rebuilt; the pattern is
// rebuilt only when the new coupling has an entry the pattern lacks (otherwise the pattern
// keeps explicit zeros, and the sparse factorisation its symbolic analysis). Residual and
// Jacobian evaluation do no allocation and no search.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "railquake/system/system.h"

namespace railquake {

class Assembler {
 public:
  using Index = std::int64_t;  // = sunindextype of SUNDIALS built with 64-bit indices

  explicit Assembler(System& system);

  System& system() { return system_; }
  const System& system() const { return system_; }
  Index size() const { return size_; }
  int num_dofs() const { return num_dofs_; }
  Index q_index(DofId d) const { return d; }
  Index v_index(DofId d) const { return num_dofs_ + d; }
  Index z_index(int component, int k) const { return 2 * num_dofs_ + z_offset_[component] + k; }

  // Initial y from the system's DOFs and the components' internal initial values; y' = 0
  // except q' = v.
  void initial_state(std::span<double> y, std::span<double> yp) const;
  // 1 for differential entries of y, 0 for algebraic (internal variables that say so).
  void differential_mask(std::span<double> id) const;

  EvalStatus residual(double t, std::span<const double> y, std::span<const double> yp,
                      std::span<double> F);
  // Values in the current pattern (col_ptr(), row_index()), size nnz().
  EvalStatus jacobian(double t, std::span<const double> y, std::span<const double> yp,
                      double cj, std::span<double> values);
  // Dense Jacobian (for checks and the dense solver), column-major size x size.
  EvalStatus jacobian_dense(double t, std::span<const double> y, std::span<const double> yp,
                            double cj, Eigen::MatrixXd& J);

  const std::vector<Index>& col_ptr() const { return col_ptr_; }
  const std::vector<Index>& row_index() const { return row_index_; }
  Index nnz() const { return static_cast<Index>(row_index_.size()); }
  // Incremented whenever the CSC pattern changes.
  std::uint64_t pattern_generation() const { return pattern_generation_; }

  int num_roots() const { return num_roots_; }
  void roots(double t, std::span<const double> y, std::span<const double> yp,
             std::span<double> g);

  // After an accepted step: components update history, then the coupling is checked.
  // Returns true when the pattern changed.
  bool accept_step(double t, std::span<const double> y, std::span<const double> yp);
  // Before a run (or on a time jump): components re-anchor at t; coupling is checked.
  bool reset_to_time(double t);
  // True when some component requested a restart in the last accept_step (cleared here).
  bool take_restart_request() {
    const bool r = restart_requested_;
    restart_requested_ = false;
    return r;
  }
  // Rebuilds the maps of components whose coupling changed; true when the pattern changed.
  bool update_coupling();

  // The local state of one of the system's components at (t, y, y'), for observers and
  // outputs (valid until the next call on this assembler; not for use inside a residual).
  LocalState local_state(const Component& c, double t, std::span<const double> y,
                         std::span<const double> yp);

  std::int64_t residual_evaluations() const { return residual_evaluations_; }
  // Residual evaluations that some component rejected as recoverable (a state past a
  // physical limit: the integrator must retry with a shorter step).
  std::int64_t rejected_residuals() const { return rejected_residuals_; }
  // The first component whose residual was not ok in the last evaluation (its type and
  // index in the system), or "" when all were: what an integrator's failure names.
  std::string last_rejecting_component() const;
  std::int64_t jacobian_evaluations() const { return jacobian_evaluations_; }
  std::int64_t pattern_rebuilds() const { return pattern_rebuilds_; }
  // Accepted steps on which some component's coupling changed (a pattern rebuild or not).
  std::int64_t coupling_changes() const { return coupling_changes_; }

 private:
  bool restart_requested_ = false;
  struct Slot {
    Component* component = nullptr;
    std::uint64_t version = 0;
    std::vector<Index> gather;      // local column -> y index (size num_cols)
    std::vector<Index> rows;        // local row -> F index (size num_rows)
    std::vector<std::pair<int, int>> structure;
    std::vector<Index> jac_pos;     // per structure entry: position in values
    Eigen::VectorXd y_loc, yp_loc, r_loc;
    Eigen::MatrixXd j_loc;
    int root_offset = 0;
    bool step_contract_checked = false;  // the default accept_step ran once (component.h)
    bool evaluates = true;               // Component::evaluates()
    bool reads_dof_rates = true;         // Component::reads_dof_rates(); false: yp_loc's q', v' part stays NaN
  };

  void build_slot(int c);
  void build_pattern();
  // Position of (row, col) in the current pattern, -1 when absent.
  Index position(Index row, Index col) const;
  // The slot's jac_pos in the current pattern; false when an entry is missing.
  bool place_slot(Slot& s);
  LocalState gather(Slot& s, double t, std::span<const double> y, std::span<const double> yp);

  System& system_;
  int num_dofs_ = 0;
  Index size_ = 0;
  int num_roots_ = 0;
  std::vector<int> z_offset_;
  std::vector<Slot> slots_;
  std::unordered_map<const Component*, int> slot_of_;
  std::vector<Index> col_ptr_, row_index_;
  std::vector<Index> fq_pos_q_, fq_pos_v_;  // positions of the F_q entries (cj and -1)
  std::uint64_t pattern_generation_ = 0;
  std::int64_t residual_evaluations_ = 0, jacobian_evaluations_ = 0, pattern_rebuilds_ = 0;
  std::int64_t rejected_residuals_ = 0;
  int last_rejecting_ = -1;  // slot of the first non-ok residual in the last evaluation
  std::int64_t coupling_changes_ = 0;
  std::vector<Index> scratch_count_, scratch_rows_, scratch_fill_;  // build_pattern's buffers
  std::vector<Index> scratch_sorted_, scratch_at_;
  std::vector<Index*> scratch_owner_;
  std::vector<std::vector<DofId>> scratch_blocks_;
};

}  // namespace railquake
