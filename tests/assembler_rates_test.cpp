// How the assembler evaluates its components' residuals:
// - it keeps each component's local residual zero between calls and zeroes an entry as it
//   adds it (Component::residual_on_zeroed): two residuals in a row are the same, also
//   after a component wrote its rows and failed fatally;
// - components that read no rate of their DOFs (Component::reads_dof_rates() false) get
//   only their internals' z' gathered and q', v' as NaN.
// - The contract's teeth: a component that says false and reads v' after all makes the
//   assembled residual NaN; one that reads only z' gets z' exactly, also after a coupling
//   change that resizes it.
// - The claim of every real component that says false, checked on a coupled system (a
//   2-car train on deck rails over blocks and girders, post-derailment contacts, the
//   default car with its air-spring stops, anti-roll bars and Maxwell yaw dampers): its
//   residual, Jacobian and roots with q', v' NaN are bit for bit those with any finite
//   q', v'.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "railquake/study/coupled_run.h"
#include "railquake/system/assembler.h"
#include "railquake/system/component.h"
#include "railquake/system/system.h"
#include "structure_support.h"
#include "test_support.h"

namespace railquake {
namespace {

// F_v = k q (+ v' when it reads it, which it should not), F_z = z' + z - q: a spring with
// a first-order internal variable that relaxes to q. Moves to other DOFs with `hop`.
class RateProbe final : public Component {
 public:
  RateProbe(std::vector<DofId> dofs, bool reads_vp_anyway)
      : Component(std::move(dofs), 1), reads_vp_anyway_(reads_vp_anyway) {}
  std::string_view type_name() const override { return "rate_probe"; }
  bool reads_dof_rates() const override { return false; }
  void hop(std::vector<DofId> dofs) { set_dofs(std::move(dofs)); }
  mutable std::vector<double> seen_qp, seen_vp, seen_zp;
  mutable int fail_fatally = 0;  // that many next calls write their rows, then say fatal

 private:
  EvalStatus DoResidual(const LocalState& s, LocalVector r) const override {
    seen_qp.assign(s.qp.begin(), s.qp.end());
    seen_vp.assign(s.vp.begin(), s.vp.end());
    seen_zp.assign(s.zp.begin(), s.zp.end());
    for (int i = 0; i < num_dofs(); ++i) r[i] = 10.0 * s.q[i] + (reads_vp_anyway_ ? s.vp[i] : 0.0);
    r[num_dofs()] = s.zp[0] + s.z[0] - s.q[0];
    if (fail_fatally > 0) {
      --fail_fatally;
      return EvalStatus::fatal;
    }
    return EvalStatus::ok;
  }
  EvalStatus DoJacobian(const LocalState&, double, LocalMatrix) const override { return EvalStatus::ok; }
  bool reads_vp_anyway_;
};

struct ProbeSystem {
  System system;
  RateProbe* probe = nullptr;
  explicit ProbeSystem(bool reads_vp_anyway) {
    for (int i = 0; i < 3; ++i) system.add_dof("d" + std::to_string(i));
    probe = &system.add<RateProbe>(std::vector<DofId>{0, 1}, reads_vp_anyway);
  }
};

// y = [q (3), v (3), z (1)], y' likewise, every entry distinct and finite.
std::vector<double> values(double base) {
  std::vector<double> v(7);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = base + 0.25 * static_cast<double>(i);
  return v;
}

TEST(AssemblerRates, AComponentThatReadsNoRatesGetsItsInternalsRatesAndNaNForTheRest) {
  ProbeSystem p(false);
  Assembler a(p.system);
  ASSERT_EQ(a.size(), 7);
  const std::vector<double> y = values(1.0), yp = values(-3.0);
  std::vector<double> F(7);
  ASSERT_EQ(a.residual(0.0, y, yp, F), EvalStatus::ok);
  const auto zi = static_cast<std::size_t>(a.z_index(0, 0));
  ASSERT_EQ(p.probe->seen_zp.size(), 1u);
  EXPECT_EQ(p.probe->seen_zp[0], yp[zi]);
  ASSERT_EQ(p.probe->seen_qp.size(), 2u);
  for (double x : p.probe->seen_qp) EXPECT_TRUE(std::isnan(x));
  for (double x : p.probe->seen_vp) EXPECT_TRUE(std::isnan(x));
  EXPECT_EQ(F[zi], yp[zi] + y[zi] - y[static_cast<std::size_t>(a.q_index(0))]);  // exact: one sum
  for (double f : F) EXPECT_TRUE(std::isfinite(f));

  // Moved onto three DOFs (a coupling change that resizes it): the same after the rebuild.
  p.probe->hop({2, 0, 1});
  a.update_coupling();
  ASSERT_EQ(a.residual(0.0, y, yp, F), EvalStatus::ok);
  ASSERT_EQ(p.probe->seen_qp.size(), 3u);
  for (double x : p.probe->seen_qp) EXPECT_TRUE(std::isnan(x));
  for (double x : p.probe->seen_vp) EXPECT_TRUE(std::isnan(x));
  EXPECT_EQ(p.probe->seen_zp[0], yp[zi]);
  EXPECT_EQ(F[zi], yp[zi] + y[zi] - y[static_cast<std::size_t>(a.q_index(2))]);
}

TEST(AssemblerRates, ResidualsInARowAreTheSameAlsoAfterAFatalOne) {
  ProbeSystem p(false);
  Assembler a(p.system);
  const std::vector<double> y = values(1.0), yp = values(-3.0);
  std::vector<double> first(7), again(7);
  ASSERT_EQ(a.residual(0.0, y, yp, first), EvalStatus::ok);
  ASSERT_EQ(a.residual(0.0, y, yp, again), EvalStatus::ok);
  EXPECT_EQ(first, again);  // a local residual left unzeroed would count twice
  p.probe->fail_fatally = 1;
  EXPECT_EQ(a.residual(0.0, y, yp, again), EvalStatus::fatal);
  ASSERT_EQ(a.residual(0.0, y, yp, again), EvalStatus::ok);
  EXPECT_EQ(first, again);
  EXPECT_EQ(first[static_cast<std::size_t>(a.v_index(0))], 10.0 * y[0]);
}

#ifndef NDEBUG
TEST(AssemblerRates, ResidualOnZeroedRefusesALocalResidualThatIsNotZero) {
  ProbeSystem p(false);
  const Eigen::VectorXd y = Eigen::VectorXd::Ones(5), yp = Eigen::VectorXd::Zero(5);
  Eigen::VectorXd r = Eigen::VectorXd::Zero(3);
  EXPECT_EQ(p.probe->residual_on_zeroed(testing::local_state(*p.probe, 0.0, y, yp), r), EvalStatus::ok);
  EXPECT_THROW(p.probe->residual_on_zeroed(testing::local_state(*p.probe, 0.0, y, yp), r), std::logic_error);
}
#endif

// residual, residual_on_zeroed and jacobian share one size check of the local state (q, v, z)
// and check their own output's size: a wrong size is a std::logic_error naming the component
// and what was wrong, before the component is called.
TEST(AssemblerRates, AWrongSizeIsRefusedWithTheComponentsName) {
  ProbeSystem p(false);
  const Eigen::VectorXd y = Eigen::VectorXd::Ones(5), yp = Eigen::VectorXd::Zero(5);
  const LocalState good = testing::local_state(*p.probe, 0.0, y, yp);
  auto message = [](const auto& call) {
    try {
      call();
    } catch (const std::logic_error& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  const std::string state_wrong = "rate_probe '': local state has the wrong size";
  for (int which = 0; which < 3; ++which) {  // q, v, z one entry short
    LocalState bad = good;
    if (which == 0) bad.q = bad.q.first(1);
    if (which == 1) bad.v = bad.v.first(1);
    if (which == 2) bad.z = bad.z.first(0);
    Eigen::VectorXd r = Eigen::VectorXd::Zero(3);
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, 5);
    EXPECT_EQ(message([&] { p.probe->residual(bad, r); }), state_wrong) << which;
    EXPECT_EQ(message([&] { p.probe->residual_on_zeroed(bad, r); }), state_wrong) << which;
    EXPECT_EQ(message([&] { p.probe->jacobian(bad, 1.0, J); }), state_wrong) << which;
  }
  Eigen::VectorXd r_short = Eigen::VectorXd::Zero(2);
  EXPECT_EQ(message([&] { p.probe->residual(good, r_short); }), "rate_probe '': local residual has the wrong size");
  EXPECT_EQ(message([&] { p.probe->residual_on_zeroed(good, r_short); }),
            "rate_probe '': local residual has the wrong size");
  Eigen::MatrixXd J_narrow = Eigen::MatrixXd::Zero(3, 4);
  EXPECT_EQ(message([&] { p.probe->jacobian(good, 1.0, J_narrow); }), "rate_probe '': local Jacobian has the wrong size");
}

TEST(AssemblerRates, AComponentThatSaysItReadsNoRatesButDoesMakesTheResidualNaN) {
  ProbeSystem p(true);
  Assembler a(p.system);
  const std::vector<double> y = values(1.0), yp = values(-3.0);
  std::vector<double> F(7);
  a.residual(0.0, y, yp, F);
  EXPECT_TRUE(std::isnan(F[static_cast<std::size_t>(a.v_index(0))]));
  EXPECT_TRUE(std::isnan(F[static_cast<std::size_t>(a.v_index(1))]));
}

TEST(AssemblerRates, EveryRealComponentThatReadsNoRatesIsIndependentOfThem) {
  const Line line = testing::uniform_line(10, true);
  const GroundMotion ground = testing::burst(2.0, 1.5, 3.0);
  CoupledCase c;
  c.line = &line;
  c.ground = &ground;
  c.dominance_time = 1.5;
  c.x_front_at_dominance = 150.0;
  CoupledRunOptions o;
  o.cars = 2;
  o.section_margin = 10.0;
  o.run_length = 50.0;
  o.lead_time = 0.5;
  o.tail_time = 0.5;
  CoupledStart start = prepare_coupled(c, o);
  ASSERT_TRUE(start.ok) << start.failure.report();
  Assembler& a = *start.assembler;
  // The state at the start with velocities made up (0.05 m/s or rad/s at most) so that the
  // dampers and creep see rates of their DOFs; z' random.
  std::vector<double> y = start.y, yp = start.yp;
  const Eigen::VectorXd dv = testing::random_vector(static_cast<int>(y.size()), 0.05, 7);
  for (DofId d = 0; d < start.system().num_dofs(); ++d) {
    y[static_cast<std::size_t>(a.v_index(d))] += dv[a.v_index(d)];
    yp[static_cast<std::size_t>(a.q_index(d))] = y[static_cast<std::size_t>(a.v_index(d))];
  }
  std::map<std::string, int> checked;
  const Eigen::VectorXd noise = testing::random_vector(64, 3.0, 11);
  for (const auto& comp : start.system().components()) {
    if (comp->reads_dof_rates() || !comp->evaluates()) continue;
    const LocalState from_assembler = a.local_state(*comp, start.t_start, y, yp);
    const int nd = comp->num_dofs(), nz = comp->num_internal();
    for (int i = 0; i < nd; ++i) {
      ASSERT_TRUE(std::isnan(from_assembler.qp[static_cast<std::size_t>(i)])) << comp->type_name();
      ASSERT_TRUE(std::isnan(from_assembler.vp[static_cast<std::size_t>(i)])) << comp->type_name();
    }
    Eigen::VectorXd yl(2 * nd + nz), ypl(2 * nd + nz);
    for (int i = 0; i < nd; ++i) {
      yl[i] = from_assembler.q[static_cast<std::size_t>(i)];
      yl[nd + i] = from_assembler.v[static_cast<std::size_t>(i)];
    }
    for (int k = 0; k < nz; ++k) {
      yl[2 * nd + k] = from_assembler.z[static_cast<std::size_t>(k)];
      ypl[2 * nd + k] = from_assembler.zp[static_cast<std::size_t>(k)];
    }
    Eigen::VectorXd r_nan(comp->num_rows()), r_any(comp->num_rows());
    Eigen::MatrixXd j_nan(comp->num_rows(), comp->num_cols()), j_any(comp->num_rows(), comp->num_cols());
    Eigen::VectorXd yp_nan = ypl, yp_any = ypl;
    for (int i = 0; i < 2 * nd; ++i) {
      yp_nan[i] = std::nan("");
      yp_any[i] = noise[i % noise.size()];
    }
    const double cj = 2500.0;
    ASSERT_EQ(comp->residual(testing::local_state(*comp, start.t_start, yl, yp_nan), r_nan), EvalStatus::ok);
    ASSERT_EQ(comp->residual(testing::local_state(*comp, start.t_start, yl, yp_any), r_any), EvalStatus::ok);
    ASSERT_EQ(comp->jacobian(testing::local_state(*comp, start.t_start, yl, yp_nan), cj, j_nan), EvalStatus::ok);
    ASSERT_EQ(comp->jacobian(testing::local_state(*comp, start.t_start, yl, yp_any), cj, j_any), EvalStatus::ok);
    for (int r = 0; r < comp->num_rows(); ++r) {
      ASSERT_TRUE(std::isfinite(r_nan[r])) << comp->type_name() << " '" << comp->name() << "' row " << r;
      ASSERT_EQ(r_nan[r], r_any[r]) << comp->type_name() << " '" << comp->name() << "' row " << r;
      for (int k = 0; k < comp->num_cols(); ++k) {
        ASSERT_TRUE(std::isfinite(j_nan(r, k))) << comp->type_name() << " '" << comp->name() << "' " << r << "," << k;
        ASSERT_EQ(j_nan(r, k), j_any(r, k)) << comp->type_name() << " '" << comp->name() << "' " << r << "," << k;
      }
    }
    if (comp->num_roots() > 0) {
      std::vector<double> g_nan(static_cast<std::size_t>(comp->num_roots())), g_any = g_nan;
      comp->roots(testing::local_state(*comp, start.t_start, yl, yp_nan), g_nan);
      comp->roots(testing::local_state(*comp, start.t_start, yl, yp_any), g_any);
      for (std::size_t k = 0; k < g_nan.size(); ++k) ASSERT_EQ(g_nan[k], g_any[k]) << comp->type_name();
    }
    ++checked[std::string(comp->type_name())];
  }
  // Every kind that says false, in the numbers a 2-car train on deck rails has of them.
  EXPECT_GE(checked["connector"], 100);
  EXPECT_EQ(checked["wheel_rail_contact"], 16);
  EXPECT_EQ(checked["post_derailment_contact"], 16);
  EXPECT_EQ(checked["anti_roll_bar"], 4);
  EXPECT_GE(checked["block_support"], 1);
}

}  // namespace
}  // namespace railquake
