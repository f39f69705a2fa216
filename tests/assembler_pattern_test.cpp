// The assembler's sparsity pattern when a component's coupling changes
// (Assembler::update_coupling): a change whose entries the current pattern already holds is
// placed in it (no new pattern, so no new symbolic factorisation), any other change rebuilds
// the pattern exactly. Either way residual and Jacobian must equal those of an assembler
// built afresh on the same system: compared entry by entry (exactly: the same sums in the
// same order per entry, explicit zeros aside).
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "railquake/elements/point_mass.h"
#include "railquake/integrators/ida.h"
#include "railquake/integrators/newmark.h"
#include "railquake/elements/spring_damper.h"
#include "railquake/system/assembler.h"
#include "railquake/system/component.h"
#include "railquake/system/system.h"

namespace railquake {
namespace {

// A spring-damper from DOF `a` to a DOF that can be moved (like a contact that moves along
// a structure): F = k (q_a - q_b) + c (v_a - v_b) on a, minus that on b.
class Hopper final : public Component {
 public:
  Hopper(DofId a, DofId b, double k, double c) : Component({a, b}, 0), k_(k), c_(c) {}
  std::string_view type_name() const override { return "hopper"; }
  void hop(DofId b) { set_dofs({dofs()[0], b}); }
  // Each evaluation in order: 'r' residual or 'j' Jacobian, and the DOF the spring then
  // ends on.
  mutable std::vector<std::pair<char, DofId>> log;
  // Hops to `b_at` at t >= t_hop (once), from accept_step, as a moving contact does.
  void hop_at(double t_hop, DofId b_at) { t_hop_ = t_hop; b_at_ = b_at; }
  bool keeps_step_history() const override { return true; }
  void accept_step(const LocalState& s) override {
    if (b_at_ >= 0 && s.t >= t_hop_) {
      hop(b_at_);
      b_at_ = -1;
    }
  }

 private:
  EvalStatus DoResidual(const LocalState& s, LocalVector r) const override {
    log.emplace_back('r', dofs()[1]);
    const double f = k_ * (s.q[0] - s.q[1]) + c_ * (s.v[0] - s.v[1]);
    r[0] = f;
    r[1] = -f;
    return EvalStatus::ok;
  }
  EvalStatus DoJacobian(const LocalState&, double, LocalMatrix J) const override {
    log.emplace_back('j', dofs()[1]);
    // Columns: q_a, q_b, v_a, v_b.
    J(0, 0) = k_; J(0, 1) = -k_; J(0, 2) = c_; J(0, 3) = -c_;
    J(1, 0) = -k_; J(1, 1) = k_; J(1, 2) = -c_; J(1, 3) = c_;
    return EvalStatus::ok;
  }
  double k_, c_;
  double t_hop_ = 0.0;
  DofId b_at_ = -1;
};

struct Chain {
  System s;
  Hopper* hopper = nullptr;
  explicit Chain(double hopper_k = 7.0) {
    std::vector<DofId> d;
    for (int i = 0; i < 5; ++i) {
      d.push_back(s.add_dof("x" + std::to_string(i)));
      s.add<PointMass>(d.back(), 10.0 + i);
    }
    for (int i = 0; i + 1 < 5; ++i) s.add<SpringDamper>(EndPoint::at(d[i]), EndPoint::at(d[i + 1]), 100.0 * (i + 1), 1.0 + i);
    s.add<SpringDamper>(EndPoint::at(d[0]), EndPoint::fixed(), 50.0, 0.5);
    hopper = &s.add<Hopper>(d[0], d[1], hopper_k, 0.3);
  }
};

// y, y' with distinct entries so that every coupling shows in the residual.
void fill(const Assembler& a, std::vector<double>& y, std::vector<double>& yp) {
  y.resize(static_cast<std::size_t>(a.size()));
  yp.resize(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) {
    y[i] = 0.01 * static_cast<double>(i + 1) * (i % 2 ? 1.0 : -1.0);
    yp[i] = 0.003 * static_cast<double>(i * i + 1);
  }
}

void expect_same_as_fresh(Assembler& a, System& s) {
  Assembler fresh(s);
  std::vector<double> y, yp;
  fill(a, y, yp);
  std::vector<double> F(y.size()), G(y.size());
  ASSERT_EQ(a.residual(0.1, y, yp, F), EvalStatus::ok);
  ASSERT_EQ(fresh.residual(0.1, y, yp, G), EvalStatus::ok);
  EXPECT_EQ(F, G);
  Eigen::MatrixXd J, K;
  ASSERT_EQ(a.jacobian_dense(0.1, y, yp, 3.0, J), EvalStatus::ok);
  ASSERT_EQ(fresh.jacobian_dense(0.1, y, yp, 3.0, K), EvalStatus::ok);
  EXPECT_EQ((J - K).cwiseAbs().maxCoeff(), 0.0);
  // The pattern holds the fresh one's entries (it may hold more: explicit zeros).
  EXPECT_GE(a.nnz(), fresh.nnz());
  for (Assembler::Index j = 0; j < fresh.size(); ++j)
    for (auto k = fresh.col_ptr()[j]; k < fresh.col_ptr()[j + 1]; ++k) {
      const auto first = a.row_index().begin() + a.col_ptr()[j], last = a.row_index().begin() + a.col_ptr()[j + 1];
      EXPECT_TRUE(std::binary_search(first, last, fresh.row_index()[k])) << "column " << j << " row " << fresh.row_index()[k];
    }
  // Every column of the CSC pattern is sorted and free of duplicates.
  for (Assembler::Index j = 0; j < a.size(); ++j) {
    const auto first = a.row_index().begin() + a.col_ptr()[j], last = a.row_index().begin() + a.col_ptr()[j + 1];
    EXPECT_TRUE(std::adjacent_find(first, last, [](auto x, auto y2) { return x >= y2; }) == last) << "column " << j;
  }
}

TEST(AssemblerPattern, ChangesInsideThePatternKeepItAndOthersRebuildIt) {
  Chain c;
  Assembler a(c.s);
  const auto g0 = a.pattern_generation();
  const auto nnz0 = a.nnz();
  expect_same_as_fresh(a, c.s);

  // 0-1 is also a spring of the chain: moving 0-1 -> 0-2 adds entries (rows 0/2, columns 2/0).
  c.hopper->hop(2);
  EXPECT_TRUE(a.update_coupling());
  EXPECT_EQ(a.pattern_generation(), g0 + 1);
  EXPECT_EQ(a.pattern_rebuilds(), 1);
  EXPECT_GT(a.nnz(), nnz0);
  expect_same_as_fresh(a, c.s);

  // Back to 0-1: every entry is in the pattern; kept, 0-2 stays as explicit zeros.
  const auto nnz2 = a.nnz();
  c.hopper->hop(1);
  EXPECT_FALSE(a.update_coupling());
  EXPECT_EQ(a.pattern_generation(), g0 + 1);
  EXPECT_EQ(a.nnz(), nnz2);
  expect_same_as_fresh(a, c.s);

  // To 0-2 again: still held.
  c.hopper->hop(2);
  EXPECT_FALSE(a.update_coupling());
  EXPECT_EQ(a.pattern_generation(), g0 + 1);
  expect_same_as_fresh(a, c.s);

  // To 0-4: new entries, an exact rebuild (0-2 is dropped: nnz is 4 more than at the start,
  // rows F_v0 and F_v4 in the columns q and v of DOFs 4 and 0).
  c.hopper->hop(4);
  EXPECT_TRUE(a.update_coupling());
  EXPECT_EQ(a.pattern_generation(), g0 + 2);
  EXPECT_EQ(a.pattern_rebuilds(), 2);
  EXPECT_EQ(a.nnz(), nnz0 + 4);
  EXPECT_EQ(a.coupling_changes(), 4);
  expect_same_as_fresh(a, c.s);
}

// A hopper that says where it will go next (Component::anticipated_dofs): the pattern
// reserves the block over its DOFs and those, so a hop into them is no rebuild, and values
// stay those of a fresh assembler (the reserved entries are explicit zeros).
class LookingHopper final : public Component {
 public:
  LookingHopper(DofId a, DofId b, std::vector<DofId> ahead) : Component({a, b}, 0), ahead_(std::move(ahead)) {}
  std::string_view type_name() const override { return "looking_hopper"; }
  void hop(DofId b, std::vector<DofId> ahead) {
    ahead_ = std::move(ahead);
    set_dofs({dofs()[0], b});
  }
  void anticipated_dofs(std::vector<DofId>& out) const override {
    if (looking) out.insert(out.end(), ahead_.begin(), ahead_.end());
  }
  // Off while the fresh assembler of a comparison is built: it must hold what the
  // components write, not what this one expects next.
  bool looking = true;

 private:
  EvalStatus DoResidual(const LocalState& s, LocalVector r) const override {
    const double f = 7.0 * (s.q[0] - s.q[1]) + 0.3 * (s.v[0] - s.v[1]);
    r[0] = f;
    r[1] = -f;
    return EvalStatus::ok;
  }
  EvalStatus DoJacobian(const LocalState&, double, LocalMatrix J) const override {
    J(0, 0) = 7.0; J(0, 1) = -7.0; J(0, 2) = 0.3; J(0, 3) = -0.3;
    J(1, 0) = -7.0; J(1, 1) = 7.0; J(1, 2) = -0.3; J(1, 3) = 0.3;
    return EvalStatus::ok;
  }
  std::vector<DofId> ahead_;
};

TEST(AssemblerPattern, AnticipatedCouplingsAreReservedSoAHopIntoThemIsNoRebuild) {
  System s;
  std::vector<DofId> d;
  for (int i = 0; i < 6; ++i) {
    d.push_back(s.add_dof("x" + std::to_string(i)));
    s.add<PointMass>(d.back(), 10.0 + i);
  }
  s.add<SpringDamper>(EndPoint::at(d[0]), EndPoint::fixed(), 50.0, 0.5);
  LookingHopper& h = s.add<LookingHopper>(d[0], d[1], std::vector<DofId>{d[2], d[3]});
  Assembler a(s);
  auto same_as_fresh = [&] {
    h.looking = false;
    expect_same_as_fresh(a, s);
    h.looking = true;
  };
  // Point masses: 6 x (F_q in q and v, F_v in v) = 18; the spring adds F_v0 in q_0 (1);
  // the block over {0, 1, 2, 3} is 4 rows x 4 DOFs x (q, v) = 32 entries, of which the
  // masses' F_vi in v_i (4) and the spring's F_v0 in q_0 (1) were there. The hopper's own
  // entries lie inside the block.
  EXPECT_EQ(a.nnz(), 18 + 1 + (32 - 5));
  same_as_fresh();
  const auto g0 = a.pattern_generation();
  // Into the anticipated DOFs: a coupling change, no rebuild.
  h.hop(d[2], {d[3], d[4]});
  EXPECT_FALSE(a.update_coupling());
  EXPECT_EQ(a.pattern_generation(), g0);
  EXPECT_EQ(a.coupling_changes(), 1);
  same_as_fresh();
  h.hop(d[3], {d[4], d[5]});
  EXPECT_FALSE(a.update_coupling());
  EXPECT_EQ(a.pattern_rebuilds(), 0);
  same_as_fresh();
  // Beyond them (DOF 5 was anticipated only after the last rebuild): a rebuild, which now
  // reserves the new block (DOFs 0, 5 and 4) and drops the old one.
  h.hop(d[5], {d[4]});
  EXPECT_TRUE(a.update_coupling());
  EXPECT_EQ(a.pattern_rebuilds(), 1);
  same_as_fresh();
  h.hop(d[4], {});
  EXPECT_FALSE(a.update_coupling());
  EXPECT_EQ(a.pattern_rebuilds(), 1);
  same_as_fresh();
}

TEST(AssemblerPattern, NoChangeIsNotACouplingChange) {
  Chain c;
  Assembler a(c.s);
  EXPECT_FALSE(a.update_coupling());
  EXPECT_EQ(a.coupling_changes(), 0);
  EXPECT_EQ(a.pattern_rebuilds(), 0);
}

// Newmark with modified Newton keeps its factorisation while it converges; a coupling change
// inside the pattern must still make it factorise anew (the old matrix couples the wrong
// DOFs). The chain is linear, so modified Newton never stalls. Two runs of 0.2 s each, with
// two changes (0-1 -> 0-2 at 0.05 s: a rebuild; 0-2 -> 0-1 at the start of the second run:
// inside the pattern), take exactly two more Jacobians than the same two runs without.
TEST(AssemblerPattern, NewmarkRefactorsAfterEveryCouplingChange) {
  auto run = [](bool hops) {
    Chain c;
    Assembler a(c.s);
    std::vector<double> y(static_cast<std::size_t>(a.size()), 0.0), yp(y.size(), 0.0);
    a.initial_state(y, yp);
    y[static_cast<std::size_t>(a.q_index(0))] = 0.01;  // released from a displaced start
    NewmarkOptions o;
    o.t_end = 0.2;
    o.step = 1e-3;
    o.output_interval = 0.01;
    o.modified_newton = true;
    if (hops) c.hopper->hop_at(0.05, 2);
    RunSummary first = NewmarkIntegrator(o).run(a, y, yp);
    if (hops) c.hopper->hop_at(0.0, 1);  // back at the first accepted step of a second run
    o.t_start = 0.2;
    o.t_end = 0.4;
    RunSummary second = NewmarkIntegrator(o).run(a, y, yp);
    first.jacobian_evaluations += second.jacobian_evaluations;
    first.coupling_changes += second.coupling_changes;
    first.pattern_rebuilds += second.pattern_rebuilds;
    return first;
  };
  const RunSummary still = run(false), moving = run(true);
  ASSERT_TRUE(still.ok()) << still.report();
  ASSERT_TRUE(moving.ok()) << moving.report();
  EXPECT_EQ(moving.coupling_changes, 2);
  EXPECT_EQ(moving.pattern_rebuilds, 1);  // the way back fits the pattern
  EXPECT_EQ(still.coupling_changes, 0);
  // The same two runs, and one refresh after each change.
  EXPECT_EQ(moving.jacobian_evaluations, still.jacobian_evaluations + 2) << moving.report() << still.report();
}

// IDA decides by itself when to refresh its Jacobian (first step, a large change of cj, a
// Newton failure); after a coupling change on an accepted step it must refresh at once
// (IdaOptions::fresh_jacobian_after_coupling_change), as Newmark does above. The hopping
// spring is stiff (1e5 N/m against chain springs of 100-400 N/m), so the old coupling's
// matrix is far from the new one. SUNDIALS' Newton evaluates the residual at the predictor,
// then sets up the linear solver if asked: so with the refresh exactly one residual of the
// new coupling comes before its first Jacobian. Without it the Newton iterations run on
// the old matrix first (at least two residuals), which is the check that makes this test
// able to fail.
TEST(AssemblerPattern, IdaRefreshesItsJacobianAtTheStepAfterACouplingChange) {
  struct Result {
    RunSummary summary;
    long residuals_before_fresh_jacobian = -1;  // -1: no Jacobian of the new coupling
  };
  auto run = [](bool fresh) {
    Chain c(1e5);
    Assembler a(c.s);
    std::vector<double> y(static_cast<std::size_t>(a.size()), 0.0), yp(y.size(), 0.0);
    a.initial_state(y, yp);
    y[static_cast<std::size_t>(a.q_index(0))] = 0.01;
    IdaOptions o;
    o.t_end = 0.2;
    o.output_interval = 0.01;
    o.rtol = 1e-6;
    o.atol = 1e-9;
    o.fresh_jacobian_after_coupling_change = fresh;
    c.hopper->hop_at(0.05, 2);
    Result r;
    r.summary = IdaIntegrator(o).run(a, y, yp);
    long residuals = 0;
    for (const auto& [kind, b] : c.hopper->log) {
      if (b != 2) continue;
      if (kind == 'j') {
        r.residuals_before_fresh_jacobian = residuals;
        break;
      }
      ++residuals;
    }
    return r;
  };
  const Result fresh = run(true), stale = run(false);
  ASSERT_TRUE(fresh.summary.ok()) << fresh.summary.report();
  ASSERT_TRUE(stale.summary.ok()) << stale.summary.report();
  EXPECT_EQ(fresh.summary.coupling_changes, 1);
  EXPECT_EQ(fresh.residuals_before_fresh_jacobian, 1) << fresh.summary.report();
  EXPECT_EQ(fresh.summary.forced_setups, 1);
  EXPECT_TRUE(stale.residuals_before_fresh_jacobian < 0 || stale.residuals_before_fresh_jacobian >= 2)
      << stale.residuals_before_fresh_jacobian << "\n" << stale.summary.report();
  EXPECT_EQ(stale.summary.forced_setups, 0);
}

}  // namespace
}  // namespace railquake

namespace railquake {
namespace {

// Component::keeps_step_history is the contract (issue 17, no hidden flag): a component
// that overrides accept_step but does not say it keeps step history would lose its history
// silently; the assembler's once-per-component check at the first accepted step names it.
class ForgetfulHopper final : public Component {
 public:
  ForgetfulHopper(DofId a, DofId b) : Component({a, b}, 0) {}
  std::string_view type_name() const override { return "forgetful"; }
  void accept_step(const LocalState&) override { ++accepted; }  // keeps_step_history() left false
  int accepted = 0;

 private:
  EvalStatus DoResidual(const LocalState& s, LocalVector r) const override {
    r[0] = s.q[0] - s.q[1];
    r[1] = s.q[1] - s.q[0];
    return EvalStatus::ok;
  }
  EvalStatus DoJacobian(const LocalState&, double, LocalMatrix J) const override {
    J(0, 0) = 1; J(0, 1) = -1; J(1, 0) = -1; J(1, 1) = 1;
    return EvalStatus::ok;
  }
};

TEST(AssemblerPattern, AnAcceptStepWithoutKeepsStepHistoryIsCaughtAtTheFirstStep) {
  System s;
  const DofId a = s.add_dof("a"), b = s.add_dof("b");
  s.add<PointMass>(a, 1.0);
  s.add<PointMass>(b, 1.0);
  s.add<ForgetfulHopper>(a, b);
  Assembler asm_(s);
  std::vector<double> y(static_cast<std::size_t>(asm_.size())), yp(y.size());
  try {
    asm_.accept_step(0.0, y, yp);
    FAIL() << "the forgotten override was not caught";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("forgetful"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("keeps_step_history"), std::string::npos) << e.what();
  }
  // A component that keeps none is checked once and then no longer gathered: the Chain's
  // springs and masses pass the check at every step.
  Chain c;
  Assembler ok(c.s);
  std::vector<double> y2(static_cast<std::size_t>(ok.size())), yp2(y2.size());
  for (int k = 0; k < 3; ++k) EXPECT_NO_THROW(ok.accept_step(0.01 * k, y2, yp2));
}

}  // namespace
}  // namespace railquake
