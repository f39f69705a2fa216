// The car under a quasi-static lateral acceleration a (a load m a along +y on every body),
// solved with KINSOL on the finite-rotation car:
// - the whole car's moment balance about the line's x axis holds in the deformed,
//   leaning configuration: the weights and loads at the displaced CGs, the rail reactions
//   at the rolled wheels' contact points and the couples of the suspension connectors
//   (force pairs along a fixed axis at ends that have moved apart) sum to zero. This is
//   the overturning moment of the leaning car (P-delta) that small rotations miss;
// - the windward wheels lift off below the rigid car's a / g = b / h_G, because the body
//   leans on its suspension towards the leeward rail (its CG moves outwards);
// - the lift-off acceleration agrees with the same balance written for the state at
//   lift-off (windward reactions zero): a / g = sum m_i (y_L - y_i) / sum m_i z_i + couples.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "railquake/elements/external_force.h"
#include "railquake/integrators/static_equilibrium.h"
#include "railquake/seismic/time_function.h"
#include "railquake/vehicle/car.h"
#include "test_support.h"

namespace railquake {
namespace {

constexpr double kG = kStandardGravity;
constexpr double kMaxA = 1.0;  // the load at "time" 1 is m * 1.0 g; time = a / g

struct TiltedCar {
  System s;
  VehicleParameters p;
  TrainHandles h;
  std::unique_ptr<Assembler> a;
  std::vector<double> y, yp;
  explicit TiltedCar(VehicleParameters vp = VehicleParameters{}) : p(std::move(vp)) {
    h = build_train(s, p, TrainSpec{1, 0.0, 1, 0.0}, std::make_shared<PrescribedRails>(PrescribedRailsSpec{}));
    const CarHandles& c = h.cars[0];
    auto load = [&](const BodyDofs& b, double mass) {
      s.add<ExternalForce>(b.dof[body_y], make_table({0.0, 1.0}, {0.0, mass * kMaxA * kG}));
    };
    load(c.body, p.body_mass);
    for (const auto& t : c.trucks) load(t, p.truck_mass);
    for (const auto& w : c.wheelsets) load(w, p.wheelset_mass);
    a = std::make_unique<Assembler>(s);
    y.assign(static_cast<std::size_t>(a->size()), 0.0);
    yp = y;
    a->initial_state(y, yp);
    static_initial_guess(*a, p, h, y);
  }
  // Static solves from the current state's acceleration to a_over_g in steps of at most
  // 0.005 g (continuation: the wheelsets first slide across the flange clearance, where a
  // standing car has no lateral stiffness but the flange's).
  double current = 0.0;
  bool solve(double a_over_g) {
    if (current == 0.0 && a_over_g > 0.0) {
      // Standing still, the conical treads give no lateral stiffness inside the flange
      // clearance (the two wheels' lateral components cancel at any y), so any lateral
      // load first slides every wheelset across it: start the Newton iteration with the
      // whole car moved over to the flanges (0.5 mm of overlap).
      const CarHandles& c = h.cars[0];
      const double shift = p.contact.flange_clearance + 0.0005;
      y[a->q_index(c.body.dof[body_y])] += shift;
      for (const auto& t : c.trucks) y[a->q_index(t.dof[body_y])] += shift;
      for (const auto& w : c.wheelsets) y[a->q_index(w.dof[body_y])] += shift;
    }
    const int n = std::max(1, static_cast<int>(std::ceil(std::abs(a_over_g - current) / 0.005)));
    const double from = current;
    for (int i = 1; i <= n; ++i)
      if (!solve_at(from + (a_over_g - from) * i / n)) return false;
    return true;
  }
  bool solve_at(double a_over_g) {
    StaticOptions o = train_static_options();
    o.time = a_over_g;
    o.function_tolerance = 1e-6;
    std::vector<double> trial = y, trial_p = yp;
    const RunSummary sum = solve_static_equilibrium(*a, o, trial, trial_p);
    last = sum.report();
    if (sum.reason != TerminationReason::completed) return false;
    y = trial;
    yp = trial_p;
    current = a_over_g;
    return true;
  }
  std::string last;
  double value(DofId d) const { return y[a->q_index(d)]; }
  WheelRailState wheel(int slot) const {
    const std::vector<double> zeros(y.size(), 0.0);
    const WheelRailContact* w = h.cars[0].wheels[static_cast<std::size_t>(slot)];
    return w->state(a->local_state(*w, 0.0, y, zeros));
  }
  double windward_load() const {  // the right wheels (y < 0): odd slots
    double n = 0.0;
    for (int slot = 1; slot < 8; slot += 2) n += wheel(slot).vertical_force;
    return n;
  }
};

// The moment about the line's x axis (through rail level at the track centre) of every
// force on the car, in the deformed state, as (sum, scale): zero at equilibrium.
std::pair<double, double> moment_balance(const TiltedCar& c, double a_over_g) {
  const CarHandles& car = c.h.cars[0];
  const VehicleParameters& p = c.p;
  double sum = 0.0, scale = 0.0;
  auto body_load = [&](const BodyDofs& b, double mass, double height) {
    const double y = c.value(b.dof[body_y]), z = height + c.value(b.dof[body_z]);
    const double m = y * (-mass * kG) - z * (mass * a_over_g * kG);  // r x F, x part: r_y F_z - r_z F_y
    sum += m;
    scale += std::abs(z * mass * kG);
  };
  body_load(car.body, p.body_mass, p.body_cg_height);
  for (const auto& t : car.trucks) body_load(t, p.truck_mass, p.truck_cg_height);
  for (const auto& w : car.wheelsets) body_load(w, p.wheelset_mass, p.contact.nominal_radius);
  // Rail reactions on the wheels at their contact points (y = s b + y_c, z = z_c; still
  // rails: y_R = z_R = 0, and z_c = rise + dr(eta)).
  for (int slot = 0; slot < 8; ++slot) {
    const WheelRailState st = c.wheel(slot);
    const int side = slot % 2 == 0 ? 1 : -1;
    const double yc = side * p.contact.contact_half_distance + st.lateral_displacement;
    const double zc = st.rise + p.contact.geometry->at(st.eta).radius_change;
    sum += yc * st.vertical_force - zc * st.lateral_force;
  }
  // Connector pairs: +f e on b at P_b, -f e on a at P_a, with P_a = P_b in the reference
  // (every suspension element joins one physical point): couple (u_b - u_a) x f e.
  const std::vector<double> zeros(c.y.size(), 0.0);
  for (const auto& comp : c.s.components()) {
    const auto* conn = dynamic_cast<const Connector*>(comp.get());
    if (!conn) continue;
    const LocalState ls = c.a->local_state(*conn, 0.0, c.y, zeros);
    auto axes = [&](const BodyPoint& pt) {
      std::array<double, kBodyAxes> q{};
      for (int ax = 0; ax < kBodyAxes; ++ax)
        if (pt.body.has(ax)) q[static_cast<std::size_t>(ax)] = c.value(pt.body.dof[static_cast<std::size_t>(ax)]);
      return q;
    };
    const Eigen::Vector3d ua = point_displacement(conn->point_a(), axes(conn->point_a()));
    const Eigen::Vector3d ub = point_displacement(conn->point_b(), axes(conn->point_b()));
    const Eigen::Vector3d couple = (ub - ua).cross(conn->force(ls) * conn->direction());
    sum += couple.x();
  }
  return {sum, scale};
}

TEST(CarTilt, MomentBalanceHoldsInTheLeaningCar) {
  TiltedCar c;
  ASSERT_TRUE(c.solve(0.0));
  for (double a : {0.1, 0.2, 0.3, 0.4, 0.5}) {
    ASSERT_TRUE(c.solve(a)) << "a = " << a << " g: " << c.last;
    const auto [sum, scale] = moment_balance(c, a);
    // KINSOL stops at max |F| <= 1e-6 N: the moments of those residuals over lever arms
    // of ~2 m are ~1e-5 N m against an overturning moment of ~5e5 N m. Bound 1e-9 of the
    // scale (5e-4 N m): the small-rotation car misses the P-delta moment of its leaning
    // body, m g y_lean ~ 3e5 N * 0.05 m = 1.5e4 N m, 3e-2 of the scale.
    EXPECT_LT(std::abs(sum), 1e-9 * scale) << "a = " << a << " g: " << sum << " N m of " << scale;
  }
}

TEST(CarTilt, WindwardWheelsLiftBeforeTheRigidCarWould) {
  TiltedCar c;
  ASSERT_TRUE(c.solve(0.0));
  const double static_load = c.windward_load();
  // Step up to the first acceleration without an equilibrium carrying the windward wheels,
  // then bisect to 1e-4 g.
  double lo = 0.0, hi = -1.0;
  for (double a = 0.05; a <= 0.80 + 1e-12; a += 0.05) {
    const std::vector<double> keep = c.y;
    const double keep_a = c.current;
    if (c.solve(a) && c.windward_load() > 1e-6 * static_load) {
      lo = a;
    } else {
      c.y = keep;
      c.current = keep_a;
      hi = a;
      break;
    }
  }
  ASSERT_GT(hi, 0.0) << "the windward wheels carry load up to 0.8 g";
  std::vector<double> y_lo = c.y;
  c.current = lo;
  while (hi - lo > 1e-4) {
    const double mid = 0.5 * (lo + hi);
    c.y = y_lo;
    c.current = lo;
    if (c.solve(mid) && c.windward_load() > 1e-6 * static_load) {
      lo = mid;
      y_lo = c.y;
    } else {
      hi = mid;
    }
  }
  c.y = y_lo;
  c.current = lo;
  ASSERT_TRUE(c.solve(lo));
  const VehicleParameters& p = c.p;
  const double hG = (p.body_mass * p.body_cg_height + 2 * p.truck_mass * p.truck_cg_height +
                     4 * p.wheelset_mass * p.contact.nominal_radius) / p.total_mass();
  const double rigid = p.contact.contact_half_distance / hG;
  const double body_roll = c.value(c.h.cars[0].body.dof[body_roll]);
  const double body_lean = c.value(c.h.cars[0].body.dof[body_y]);
  RecordProperty("lift_off_a_over_g", std::to_string(lo));
  RecordProperty("rigid_car_a_over_g", std::to_string(rigid));
  RecordProperty("body_roll_at_lift_off_rad", std::to_string(body_roll));
  RecordProperty("body_lateral_at_lift_off_m", std::to_string(body_lean));
  // The body leans outwards (towards +y, rolling towards the leeward side: negative roll
  // lifts the right side... the load pushes +y, so the right (windward) side rises).
  EXPECT_GT(body_lean, 0.0);
  // The lean moves the body's CG by ~ (Hb - roll centre) * roll + the suspension's lateral
  // play: the lift-off comes measurably earlier than the rigid car's 0.648 g. The balance
  // at lift-off, with the windward reactions zero, is the static calculation of the
  // lift-off acceleration itself (MomentBalanceHoldsInTheLeaningCar checks it at every a).
  EXPECT_LT(lo, rigid - 0.02);
  EXPECT_GT(lo, 0.3);
  const auto [sum, scale] = moment_balance(c, lo);
  EXPECT_LT(std::abs(sum), 1e-9 * scale);
}

}  // namespace
}  // namespace railquake
