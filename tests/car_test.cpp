// The 31-DOF car assembled from generic parts: DOF count, static equilibrium with KINSOL
// (every wheel carries its share; the sum is the car's weight), symmetry, and the
// Jacobian of the whole assembled car against finite differences.
#include <gtest/gtest.h>

#include <cmath>

#include "railquake/vehicle/derailment_monitor.h"
#include "railquake/integrators/static_equilibrium.h"
#include "railquake/system/jacobian_check.h"
#include "railquake/vehicle/car.h"
#include "test_support.h"

namespace railquake {
namespace {

std::shared_ptr<const RailInput> still() { return std::make_shared<PrescribedRails>(PrescribedRailsSpec{}); }

struct OneCar {
  System s;
  VehicleParameters p;
  TrainHandles h;
  explicit OneCar(double speed = 0.0, std::shared_ptr<const RailInput> rails = still(), int cars = 1) {
    h = build_train(s, p, TrainSpec{cars, speed, 1, 0.0}, std::move(rails));
  }
};

std::vector<double> static_state(OneCar& c, Assembler& a, RunSummary* out = nullptr) {
  testing::State st(a);
  StaticOptions o = train_static_options();
  o.function_tolerance = 1e-6;  // N; forces up to 1e5 N, round-off ~1e-10 N
  const RunSummary sum = solve_train_static(a, c.p, c.h, st.y, st.yp, o);
  if (out) *out = sum;
  EXPECT_EQ(sum.reason, TerminationReason::completed) << sum.report();
  return st.y;
}

TEST(Car, HasThirtyOneDofs) {
  OneCar c;
  EXPECT_EQ(c.s.num_dofs(), 31);
  // 7 bodies, 8 contacts, 2 x (6 air spring + 2 yaw damper + lateral damper + stopper)
  // + 4 x 6 primary connectors = 59 components; since issue 15 also per truck 2 air-spring
  // stroke stops and 1 anti-roll bar: 65.
  EXPECT_EQ(c.s.components().size(), 7u + 8u + 20u + 24u + 2u * 3u);
}

TEST(Car, StaticWheelLoadsSumToTheWeight) {
  OneCar c;
  Assembler a(c.s);
  RunSummary sum;
  const std::vector<double> y = static_state(c, a, &sum);
  std::vector<double> zeros(y.size(), 0.0);
  double total = 0.0;
  for (const WheelRailContact* w : c.h.cars[0].wheels) {
    const WheelRailState st = w->state(a.local_state(*w, 0.0, y, zeros));
    // Level track, symmetric car: each wheel carries total weight / 8 = 56.4 kN. The body's
    // pitch lever and the truck's wheelbase are symmetric, so equal to the solver's
    // tolerance: 1e-6 relative.
    EXPECT_NEAR(st.vertical_force, c.p.static_wheel_load(), 1e-6 * c.p.static_wheel_load()) << w->name();
    total += st.vertical_force;
  }
  EXPECT_NEAR(total, c.p.total_mass() * kStandardGravity, 1e-6 * total);
  EXPECT_NEAR(c.p.static_wheel_load(), 56.4e3, 50.0);  // parameters.md [D] rounds 56.39 kN
  EXPECT_LE(sum.nonlinear_iterations, 10);
}

TEST(Car, StaticStateIsSymmetric) {
  // No lateral, roll or yaw motion at rest on level track.
  OneCar c;
  Assembler a(c.s);
  const std::vector<double> y = static_state(c, a);
  for (DofId d = 0; d < c.s.num_dofs(); ++d) {
    const std::string& n = c.s.dof_name(d);
    if (n.ends_with(".y") || n.ends_with(".roll") || n.ends_with(".yaw"))
      EXPECT_NEAR(y[a.q_index(d)], 0.0, 1e-12) << n;
  }
}

TEST(Car, WholeCarJacobianMatchesFiniteDifferences) {
  OneCar c(75.0);
  Assembler a(c.s);
  std::vector<double> y = static_state(c, a);
  // Perturb into a general state: lateral offsets, rotations, velocities.
  Eigen::VectorXd Y = Eigen::Map<Eigen::VectorXd>(y.data(), y.size());
  for (DofId d = 0; d < c.s.num_dofs(); ++d) {
    Y[a.q_index(d)] += 1e-4 * std::sin(1.7 * d);
    Y[a.v_index(d)] = 1e-2 * std::cos(0.9 * d);
  }
  const Eigen::VectorXd Yp = Eigen::VectorXd::Zero(Y.size());
  JacobianCheckOptions o;
  o.tolerance = 1e-5;  // 150 columns of FD on stiff (1e9 N/m) rows: round-off ~1e-7 relative
  const auto r = check_system_jacobian(a, 0.1, Y, Yp, 200.0, o);
  EXPECT_TRUE(r.ok) << r.report();
}

}  // namespace
}  // namespace railquake
