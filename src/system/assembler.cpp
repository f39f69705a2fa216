#include "railquake/system/assembler.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace railquake {

Assembler::Assembler(System& system) : system_(system) {
  num_dofs_ = system.num_dofs();
  const auto& comps = system.components();
  slots_.resize(comps.size());
  z_offset_.resize(comps.size());
  int z = 0, roots = 0;
  for (std::size_t c = 0; c < comps.size(); ++c) {
    slots_[c].component = comps[c].get();
    slot_of_.emplace(comps[c].get(), static_cast<int>(c));
    z_offset_[c] = z;
    z += comps[c]->num_internal();
    slots_[c].root_offset = roots;
    roots += comps[c]->num_roots();
  }
  num_roots_ = roots;
  size_ = 2 * static_cast<Index>(num_dofs_) + z;
  for (std::size_t c = 0; c < slots_.size(); ++c) build_slot(static_cast<int>(c));
  build_pattern();
}

void Assembler::build_slot(int c) {
  Slot& s = slots_[c];
  const Component& comp = *s.component;
  const int nd = comp.num_dofs(), nz = comp.num_internal();
  s.gather.resize(comp.num_cols());
  s.rows.resize(comp.num_rows());
  for (int i = 0; i < nd; ++i) {
    const DofId d = comp.dofs()[i];
    if (d < 0 || d >= num_dofs_) {
      throw std::logic_error(std::string(comp.type_name()) + " '" + comp.name() +
                             "' couples to a DOF that does not exist");
    }
    s.gather[i] = q_index(d);
    s.gather[nd + i] = v_index(d);
    s.rows[i] = v_index(d);
  }
  for (int k = 0; k < nz; ++k) {
    s.gather[2 * nd + k] = z_index(c, k);
    s.rows[nd + k] = z_index(c, k);
  }
  // A component that does not evaluate has no entries (whatever its jacobian_structure).
  s.structure = comp.evaluates() ? comp.jacobian_structure() : std::vector<std::pair<int, int>>{};
  s.y_loc.resize(comp.num_cols());
  s.yp_loc.resize(comp.num_cols());
  s.reads_dof_rates = comp.reads_dof_rates();
  // Written once here; gather leaves them when the component reads no rate of its DOFs.
  if (!s.reads_dof_rates) s.yp_loc.head(2 * nd).setConstant(std::numeric_limits<double>::quiet_NaN());
  s.evaluates = comp.evaluates();
  s.r_loc.setZero(s.evaluates ? comp.num_rows() : 0);
  s.j_loc.resize(s.evaluates ? comp.num_rows() : 0, s.evaluates ? comp.num_cols() : 0);
  s.version = comp.coupling_version();
}

void Assembler::build_pattern() {
  // CSC by a counting pass over columns (no global sort): count the entries of each column
  // (duplicates included), place them with who wrote them, then per column sort and
  // deduplicate its rows and resolve every writer's position through a row -> position map
  // of that column (no binary search per entry: a rebuild places every slot).
  const auto n = static_cast<std::size_t>(size_);
  std::vector<Index>& count = scratch_count_;
  count.assign(n + 1, 0);
  for (DofId d = 0; d < num_dofs_; ++d) {
    ++count[static_cast<std::size_t>(q_index(d)) + 1];  // dF_q/dq' = cj
    ++count[static_cast<std::size_t>(v_index(d)) + 1];  // dF_q/dv = -1
  }
  for (const Slot& s : slots_)
    for (auto [r, c] : s.structure) ++count[static_cast<std::size_t>(s.gather[c]) + 1];
  // The anticipated couplings (Component::anticipated_dofs): a dense block over each such
  // component's DOFs and its anticipated ones, entries nobody writes.
  std::vector<std::vector<DofId>>& block = scratch_blocks_;
  block.assign(slots_.size(), {});
  std::vector<DofId> ahead;
  for (std::size_t c = 0; c < slots_.size(); ++c) {
    ahead.clear();
    slots_[c].component->anticipated_dofs(ahead);
    if (ahead.empty()) continue;
    std::vector<DofId>& b = block[c];
    b = slots_[c].component->dofs();
    for (DofId d : ahead)
      if (d >= 0 && d < num_dofs_ && std::find(b.begin(), b.end(), d) == b.end()) b.push_back(d);
    for (DofId col : b) {
      count[static_cast<std::size_t>(q_index(col)) + 1] += static_cast<Index>(b.size());
      count[static_cast<std::size_t>(v_index(col)) + 1] += static_cast<Index>(b.size());
    }
  }
  for (std::size_t j = 0; j < n; ++j) count[j + 1] += count[j];
  std::vector<Index>& rows = scratch_rows_;
  rows.resize(static_cast<std::size_t>(count[n]));
  // Who wrote each placed entry: where its position goes (an entry of fq_pos_q_, fq_pos_v_
  // or a slot's jac_pos).
  std::vector<Index*>& owner = scratch_owner_;
  owner.resize(rows.size());
  std::vector<Index>& fill = scratch_fill_;
  fill.assign(count.begin(), count.end() - 1);
  fq_pos_q_.resize(num_dofs_);
  fq_pos_v_.resize(num_dofs_);
  auto place = [&](Index col, Index row, Index* where) {
    const auto k = static_cast<std::size_t>(fill[static_cast<std::size_t>(col)]++);
    rows[k] = row;
    owner[k] = where;
  };
  for (DofId d = 0; d < num_dofs_; ++d) {
    place(q_index(d), q_index(d), &fq_pos_q_[static_cast<std::size_t>(d)]);
    place(v_index(d), q_index(d), &fq_pos_v_[static_cast<std::size_t>(d)]);
  }
  for (Slot& s : slots_) {
    s.jac_pos.resize(s.structure.size());
    for (std::size_t e = 0; e < s.structure.size(); ++e) {
      auto [r, c] = s.structure[e];
      place(s.gather[c], s.rows[r], &s.jac_pos[e]);
    }
  }
  for (const std::vector<DofId>& b : block)
    for (DofId col : b)
      for (DofId row : b) {
        place(q_index(col), v_index(row), nullptr);
        place(v_index(col), v_index(row), nullptr);
      }

  std::vector<Index> col_ptr(n + 1, 0), row_index;
  row_index.reserve(rows.size());
  std::vector<Index>& sorted = scratch_sorted_;
  std::vector<Index>& at = scratch_at_;  // row -> its position in the column being placed
  at.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    const auto first = static_cast<std::size_t>(count[j]), last = static_cast<std::size_t>(count[j + 1]);
    sorted.assign(rows.begin() + static_cast<std::ptrdiff_t>(first), rows.begin() + static_cast<std::ptrdiff_t>(last));
    std::sort(sorted.begin(), sorted.end());
    sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
    for (Index row : sorted) {
      at[static_cast<std::size_t>(row)] = static_cast<Index>(row_index.size());
      row_index.push_back(row);
    }
    col_ptr[j + 1] = static_cast<Index>(row_index.size());
    for (std::size_t k = first; k < last; ++k)
      if (owner[k]) *owner[k] = at[static_cast<std::size_t>(rows[k])];
  }

  const bool changed = col_ptr != col_ptr_ || row_index != row_index_;
  if (changed) {
    col_ptr_ = std::move(col_ptr);
    row_index_ = std::move(row_index);
    ++pattern_generation_;
    if (pattern_generation_ > 1) ++pattern_rebuilds_;
  }
}

Assembler::Index Assembler::position(Index row, Index col) const {
  auto first = row_index_.begin() + col_ptr_[col];
  auto last = row_index_.begin() + col_ptr_[col + 1];
  auto it = std::lower_bound(first, last, row);
  if (it == last || *it != row) return -1;
  return static_cast<Index>(it - row_index_.begin());
}

bool Assembler::place_slot(Slot& s) {
  s.jac_pos.resize(s.structure.size());
  for (std::size_t e = 0; e < s.structure.size(); ++e) {
    auto [r, c] = s.structure[e];
    s.jac_pos[e] = position(s.rows[r], s.gather[c]);
    if (s.jac_pos[e] < 0) return false;
  }
  return true;
}

LocalState Assembler::gather(Slot& s, double t, std::span<const double> y,
                             std::span<const double> yp) {
  const Index n = static_cast<Index>(s.gather.size());
  const std::size_t nd = s.component->num_dofs(), nz = s.component->num_internal();
  for (Index i = 0; i < n; ++i) s.y_loc[i] = y[s.gather[i]];
  for (Index i = s.reads_dof_rates ? 0 : static_cast<Index>(2 * nd); i < n; ++i) s.yp_loc[i] = yp[s.gather[i]];
  LocalState st;
  st.t = t;
  std::span<const double> ya(s.y_loc.data(), n), ypa(s.yp_loc.data(), n);
  st.q = ya.subspan(0, nd);
  st.v = ya.subspan(nd, nd);
  st.z = ya.subspan(2 * nd, nz);
  st.qp = ypa.subspan(0, nd);
  st.vp = ypa.subspan(nd, nd);
  st.zp = ypa.subspan(2 * nd, nz);
  return st;
}

LocalState Assembler::local_state(const Component& c, double t, std::span<const double> y,
                                  std::span<const double> yp) {
  auto it = slot_of_.find(&c);
  if (it == slot_of_.end()) throw std::invalid_argument("component is not part of this system");
  Slot& slot = slots_[it->second];
  // Maps are rebuilt in accept_step / reset_to_time; only a change made since then (outside
  // an integrator) needs the rebuild here, so observers pay O(1) per call.
  if (slot.version != c.coupling_version()) update_coupling();
  return gather(slot, t, y, yp);
}

void Assembler::initial_state(std::span<double> y, std::span<double> yp) const {
  std::fill(y.begin(), y.end(), 0.0);
  std::fill(yp.begin(), yp.end(), 0.0);
  for (DofId d = 0; d < num_dofs_; ++d) {
    y[q_index(d)] = system_.initial_displacement(d);
    y[v_index(d)] = system_.initial_velocity(d);
    yp[q_index(d)] = system_.initial_velocity(d);
  }
  for (std::size_t c = 0; c < slots_.size(); ++c)
    for (int k = 0; k < slots_[c].component->num_internal(); ++k)
      y[z_index(static_cast<int>(c), k)] = slots_[c].component->internal_initial_value(k);
}

void Assembler::differential_mask(std::span<double> id) const {
  std::fill(id.begin(), id.end(), 1.0);
  for (std::size_t c = 0; c < slots_.size(); ++c)
    for (int k = 0; k < slots_[c].component->num_internal(); ++k)
      if (!slots_[c].component->internal_is_differential(k))
        id[z_index(static_cast<int>(c), k)] = 0.0;
}

EvalStatus Assembler::residual(double t, std::span<const double> y, std::span<const double> yp,
                               std::span<double> F) {
  ++residual_evaluations_;
  std::fill(F.begin(), F.end(), 0.0);
  for (DofId d = 0; d < num_dofs_; ++d) F[q_index(d)] = yp[q_index(d)] - y[v_index(d)];
  EvalStatus status = EvalStatus::ok;
  last_rejecting_ = -1;
  for (Slot& s : slots_) {
    if (!s.evaluates) continue;
    const LocalState st = gather(s, t, y, yp);
    // r_loc is all zero between calls (build_slot, and each entry is zeroed as it is added;
    // a throwing or fatal component's entries are zeroed before leaving).
    EvalStatus own;
    try {
      own = s.component->residual_on_zeroed(st, s.r_loc);
    } catch (...) {
      s.r_loc.setZero();
      throw;
    }
    if (own != EvalStatus::ok && last_rejecting_ < 0) last_rejecting_ = static_cast<int>(&s - slots_.data());
    status = worst(status, own);
    if (status == EvalStatus::fatal) {
      s.r_loc.setZero();
      return status;
    }
    for (std::size_t r = 0; r < s.rows.size(); ++r) {
      F[s.rows[r]] += s.r_loc[static_cast<Index>(r)];
      s.r_loc[static_cast<Index>(r)] = 0.0;
    }
  }
  if (status == EvalStatus::recoverable) ++rejected_residuals_;
  return status;
}

std::string Assembler::last_rejecting_component() const {
  if (last_rejecting_ < 0) return "";
  const Component& c = *slots_[static_cast<std::size_t>(last_rejecting_)].component;
  return std::string(c.type_name()) + " #" + std::to_string(last_rejecting_);
}

EvalStatus Assembler::jacobian(double t, std::span<const double> y, std::span<const double> yp,
                               double cj, std::span<double> values) {
  ++jacobian_evaluations_;
  std::fill(values.begin(), values.end(), 0.0);
  for (DofId d = 0; d < num_dofs_; ++d) {
    values[fq_pos_q_[d]] += cj;
    values[fq_pos_v_[d]] -= 1.0;
  }
  EvalStatus status = EvalStatus::ok;
  for (Slot& s : slots_) {
    if (!s.evaluates) continue;
    const LocalState st = gather(s, t, y, yp);
    status = worst(status, s.component->jacobian(st, cj, s.j_loc));
    if (status == EvalStatus::fatal) return status;
    for (std::size_t e = 0; e < s.structure.size(); ++e) {
      auto [r, c] = s.structure[e];
      values[s.jac_pos[e]] += s.j_loc(r, c);
    }
  }
  return status;
}

EvalStatus Assembler::jacobian_dense(double t, std::span<const double> y,
                                     std::span<const double> yp, double cj, Eigen::MatrixXd& J) {
  std::vector<double> values(row_index_.size());
  const EvalStatus status = jacobian(t, y, yp, cj, values);
  J.setZero(size_, size_);
  for (Index j = 0; j < size_; ++j)
    for (Index k = col_ptr_[j]; k < col_ptr_[j + 1]; ++k) J(row_index_[k], j) = values[k];
  return status;
}

void Assembler::roots(double t, std::span<const double> y, std::span<const double> yp,
                      std::span<double> g) {
  for (Slot& s : slots_) {
    const int nr = s.component->num_roots();
    if (nr == 0) continue;
    const LocalState st = gather(s, t, y, yp);
    s.component->roots(st, g.subspan(s.root_offset, nr));
  }
}

bool Assembler::accept_step(double t, std::span<const double> y, std::span<const double> yp) {
  for (Slot& s : slots_) {
    Component& c = *s.component;
    if (!c.keeps_step_history()) {
      if (s.step_contract_checked) continue;
      // Once: the default accept_step must be the one that runs (component.h).
      c.accept_step(gather(s, t, y, yp));
      if (!c.default_accept_step_ran())
        throw std::logic_error(std::string(c.type_name()) + " '" + c.name() +
                               "' overrides accept_step but keeps_step_history() is false: its history would "
                               "not be kept (override keeps_step_history to return true)");
      s.step_contract_checked = true;
      continue;
    }
    c.accept_step(gather(s, t, y, yp));
    if (c.take_restart_request()) restart_requested_ = true;
  }
  return update_coupling();
}

bool Assembler::reset_to_time(double t) {
  for (Slot& s : slots_) s.component->reset_to_time(t);
  return update_coupling();
}

bool Assembler::update_coupling() {
  // A changed component whose new entries all lie in the current pattern is placed in it
  // (the pattern then holds entries no one writes: explicit zeros). Only when some entry is
  // missing is the pattern rebuilt, exactly, from every component's current structure; so a
  // contact that moves back into couplings the pattern still has (a wheel leaving a deck
  // transition for the row beyond it) costs neither a rebuild nor a new symbolic
  // factorisation.
  bool any = false, fits = true;
  for (std::size_t c = 0; c < slots_.size(); ++c) {
    if (slots_[c].version != slots_[c].component->coupling_version()) {
      build_slot(static_cast<int>(c));
      any = true;
      if (fits && !place_slot(slots_[c])) fits = false;
    }
  }
  if (!any) return false;
  ++coupling_changes_;
  if (fits) return false;
  const auto before = pattern_generation_;
  build_pattern();
  return pattern_generation_ != before;
}

}  // namespace railquake
