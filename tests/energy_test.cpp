// Undamped 3-DOF chain: Newmark average acceleration conserves the energy
// E = 1/2 v'Mv + 1/2 q'Kq of a linear system exactly (the trapezoidal rule is symplectic
// for quadratic energies; Hughes, sec. 9.1.3), so only Newton's tolerance and round-off
// remain. HHT with alpha < 0 must dissipate it.
#include <gtest/gtest.h>

#include "railquake/elements/point_mass.h"
#include "railquake/elements/spring_damper.h"
#include "railquake/integrators/newmark.h"
#include "test_support.h"

namespace railquake {
namespace {

class EnergyWatch final : public Observer {
 public:
  bool on_output(double, std::span<const double> y, std::span<const double>) override {
    const double q0 = y[0], q1 = y[1], q2 = y[2], v0 = y[3], v1 = y[4], v2 = y[5];
    const double E = 0.5 * (1.0 * v0 * v0 + 2.0 * v1 * v1 + 0.5 * v2 * v2) +
                     0.5 * (4e3 * q0 * q0 + 2e3 * (q1 - q0) * (q1 - q0) + 1e3 * (q2 - q1) * (q2 - q1));
    if (energies.empty()) E0 = E;
    energies.push_back(E);
    return true;
  }
  double E0 = 0.0;
  std::vector<double> energies;
};

EnergyWatch energy_history(double alpha) {
  System s;
  const DofId a = s.add_dof("a", 0.01), b = s.add_dof("b", -0.02, 0.3), c = s.add_dof("c", 0.0, -0.5);
  s.add<PointMass>(a, 1.0);
  s.add<PointMass>(b, 2.0);
  s.add<PointMass>(c, 0.5);
  s.add<SpringDamper>(EndPoint::at(a), EndPoint::fixed(), 4e3, 0.0);
  s.add<SpringDamper>(EndPoint::at(b), EndPoint::at(a), 2e3, 0.0);
  s.add<SpringDamper>(EndPoint::at(c), EndPoint::at(b), 1e3, 0.0);
  Assembler asmb(s);
  testing::State st(asmb);
  NewmarkOptions o;
  o.t_end = 10.0;
  o.step = 2e-3;  // about 30 steps per period of the highest mode (~17 Hz)
  o.output_interval = 2e-3;
  o.hht_alpha = alpha;
  o.force_tolerance = 1e-10;
  o.displacement_tolerance = 0.0;
  EnergyWatch w;
  const RunSummary sum = NewmarkIntegrator(o).run(asmb, st.y, st.yp, &w);
  EXPECT_EQ(sum.reason, TerminationReason::completed) << sum.report();
  EXPECT_EQ(sum.steps, 5000);
  return w;
}

double max_drift(double alpha) {
  const EnergyWatch w = energy_history(alpha);
  double drift = 0.0;
  for (double E : w.energies) drift = std::max(drift, std::abs(E - w.E0) / w.E0);
  return drift;
}

TEST(Energy, AverageAccelerationConservesEnergy) {
  // 5000 steps, each converged to 1e-10 N on forces of ~100 N; measured drift 1.4e-13.
  EXPECT_LT(max_drift(0.0), 1e-11);
}

TEST(Energy, HhtAlphaDissipates) {
  // alpha = -0.3 damps the 17 Hz mode strongly over 10 s; measured loss 8 %. Dissipation,
  // not growth: the energy never rises above its start (beyond Newton's 1e-10 N tolerance
  // on ~100 N forces, 1e-9 relative), and the loss at the end lies within 2x of the
  // measured 8 % (an |drift| test alone would pass a scheme that adds energy).
  const EnergyWatch w = energy_history(-0.3);
  ASSERT_FALSE(w.energies.empty());
  double highest = 0.0;
  for (double E : w.energies) highest = std::max(highest, (E - w.E0) / w.E0);
  EXPECT_LT(highest, 1e-9);
  const double loss = (w.E0 - w.energies.back()) / w.E0;
  EXPECT_GT(loss, 0.04);
  EXPECT_LT(loss, 0.16);
  // Less dissipation for a smaller |alpha|: the loss grows with |alpha|.
  const EnergyWatch mild = energy_history(-0.1);
  EXPECT_LT((mild.E0 - mild.energies.back()) / mild.E0, loss);
  EXPECT_GT((mild.E0 - mild.energies.back()) / mild.E0, 0.0);
}

}  // namespace
}  // namespace railquake
