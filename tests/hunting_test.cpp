// A free conical wheelset on tangent track (no suspension) runs in kinematic hunting with
// Klingel's wavelength (1883)  lambda = 2 pi sqrt(r0 b / gamma) = 22.49 m for r0 = 0.43 m,
// b = 0.745 m, gamma = 1/40.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "railquake/contact/wheel_rail_contact.h"
#include "railquake/integrators/ida.h"
#include "railquake/integrators/static_equilibrium.h"
#include "railquake/elements/rigid_body.h"
#include "test_support.h"

namespace railquake {
namespace {

TEST(Hunting, FreeWheelsetHasKlingelsWavelength) {
  const double V = 5.0;  // slow: inertia and creep compliance shift the wavelength little
  const WheelRailParameters p;
  System s;
  const BodyDofs ws = add_body_dofs(s, "ws", "y z roll yaw");
  RigidBodyProperties body;
  body.mass = 2000;
  body.roll_inertia = body.yaw_inertia = 1045;
  body.spin_inertia = 133;
  body.spin_rate = wheelset_spin_rate(V, p.nominal_radius);
  s.add<RigidBody>(ws, body);
  auto rails = std::make_shared<PrescribedRails>(PrescribedRailsSpec{});
  const WheelsetDofs wd{ws.dof[body_y], ws.dof[body_z], ws.dof[body_roll], ws.dof[body_yaw]};
  for (int side : {1, -1}) s.add<WheelRailContact>(wd, side, WheelPath{0.0, V, 1}, p, rails);
  Assembler a(s);
  testing::State st(a);
  st.y[a.q_index(wd.z)] = -p.hertz_G * std::pow(body.mass * kStandardGravity / 2, 2.0 / 3.0);
  StaticOptions so;
  so.jacobian_shift = 1.0;  // lateral is free in statics
  ASSERT_TRUE(solve_static_equilibrium(a, so, st.y, st.yp).ok());
  st.y[a.q_index(wd.y)] = 0.002;  // 2 mm off centre: well inside the 6 mm flange clearance

  IdaOptions o;
  o.t_end = 16.0;  // 80 m, 3.5 wavelengths
  o.output_interval = 1e-3;
  o.rtol = 1e-5;
  o.atol = 1e-8;
  testing::Recorder rec({a.q_index(wd.y)});
  ASSERT_TRUE(IdaIntegrator(o).run(a, st.y, st.yp, &rec).ok());
  std::vector<double> crossings;  // downward zero crossings of y
  for (std::size_t i = 1; i < rec.times.size(); ++i) {
    const double y0 = rec.values[i - 1][0], y1 = rec.values[i][0];
    if (y0 > 0.0 && y1 <= 0.0)
      crossings.push_back(rec.times[i - 1] + (rec.times[i] - rec.times[i - 1]) * y0 / (y0 - y1));
  }
  ASSERT_GE(crossings.size(), 3u);
  const double wavelength = V * (crossings.back() - crossings.front()) / (crossings.size() - 1);
  const double klingel = 2.0 * std::numbers::pi * std::sqrt(p.nominal_radius * p.contact_half_distance / (1.0 / 40.0));
  // Measured 22.66 m (+0.75 %): Klingel's formula is the kinematic limit (rigid, no inertia);
  // finite creep coefficients and the yaw/roll inertia lengthen the wave slightly. Bound 1.5 %.
  EXPECT_NEAR(wavelength, klingel, 0.015 * klingel);
  EXPECT_GT(wavelength, klingel);  // the dynamic correction lengthens it
}

}  // namespace
}  // namespace railquake
