// The car under a lateral acceleration a ramped slowly from 0 to 0.8 g over 40 s (a load
// m a along +y on every body; quasi-static against roll modes of 0.5-1.3 Hz), standing on
// still rails, integrated by IDA:
// - the whole car's moment balance about the line's x axis holds in the deformed, leaning
//   configuration at every output: what the bodies need (their residual rows) equals the
//   moment of the loads at the displaced CGs, the rail reactions at the rolled wheels'
//   contact points and the couples of the suspension connectors. That is the overturning
//   moment of the leaning car (P-delta), which the small-rotation car misses;
// - the windward wheels lift off below the rigid car's a / g = b / h_G, because the body
//   leans on its suspension towards the leeward rail (its CG moves outwards);
// - past lift-off the car is seen to roll over.
// (A KINSOL path over the same loads was tried first: standing still, a conical tread gives
// no lateral stiffness inside the 6 mm flange clearance, and Newton's steps across that
// plateau fail; the slow ramp crosses it dynamically.)
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "railquake/vehicle/derailment_monitor.h"
#include "railquake/elements/external_force.h"
#include "railquake/integrators/ida.h"
#include "railquake/integrators/observer.h"
#include "railquake/integrators/static_equilibrium.h"
#include "railquake/seismic/time_function.h"
#include "railquake/vehicle/car.h"
#include "railquake/elements/rigid_body.h"
#include "test_support.h"

namespace railquake {
namespace {

constexpr double kG = kStandardGravity;
constexpr double kRampTime = 40.0;  // s: 0 -> kMaxA over the run (the roll modes are ~0.5-1.3 Hz)
constexpr double kMaxA = 0.8;       // g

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
      s.add<ExternalForce>(b.dof[body_y], make_table({0.0, kRampTime}, {0.0, mass * kMaxA * kG}));
    };
    load(c.body, p.body_mass);
    for (const auto& t : c.trucks) load(t, p.truck_mass);
    for (const auto& w : c.wheelsets) load(w, p.wheelset_mass);
    a = std::make_unique<Assembler>(s);
    y.assign(static_cast<std::size_t>(a->size()), 0.0);
    yp = y;
    a->initial_state(y, yp);
    StaticOptions o = train_static_options();
    o.function_tolerance = 1e-6;
    const RunSummary sum = solve_train_static(*a, p, h, y, yp, o);
    EXPECT_EQ(sum.reason, TerminationReason::completed) << sum.report();
  }
};

double value(const TiltedCar& c, std::span<const double> y, DofId d) { return y[c.a->q_index(d)]; }

WheelRailState wheel(const TiltedCar& c, int slot, std::span<const double> y, std::span<const double> yp) {
  const WheelRailContact* w = c.h.cars[0].wheels[static_cast<std::size_t>(slot)];
  return w->state(c.a->local_state(*w, 0.0, y, yp));
}

// The moment about the line's x axis (through rail level at the track centre) of all
// forces on the car but gravity, two ways, as (difference, scale): from the bodies' own
// residual rows (what each body needs from outside: m y'', m (z'' + g) and its roll row,
// the line-frame x moment about its CG, so that sum y_i r_z,i - z_i r_y,i + r_roll,i is the
// moment of every non-gravity force on it), and from the forces themselves: the lateral
// loads m a at the CGs, the rail reactions at the rolled wheels' contact points (still
// rails: y = s b + y_c, z = z_c = rise + dr(eta)) and the connector pairs (+f e on b at P_b,
// -f e on a at P_a; P_a = P_b in the reference for every suspension element: the couple
// (u_b - u_a) x f e). Zero in a consistent mechanics at any state; small rotations miss the
// turning of the lever arms (P-delta) and leave the difference.
std::pair<double, double> moment_balance(const TiltedCar& c, double t, std::span<const double> y,
                                         std::span<const double> yp) {
  const CarHandles& car = c.h.cars[0];
  const VehicleParameters& p = c.p;
  const double a_now = kMaxA * kG * t / kRampTime;
  double from_bodies = 0.0, from_forces = 0.0, scale = 0.0;
  auto body = [&](const BodyDofs& b, double mass, double height) {
    const double yb = value(c, y, b.dof[body_y]), zb = height + value(c, y, b.dof[body_z]);
    from_forces += -zb * mass * a_now;  // the load m a along +y at the CG
    scale += mass * kG * std::abs(zb);
  };
  body(car.body, p.body_mass, p.body_cg_height);
  for (const auto& tr : car.trucks) body(tr, p.truck_mass, p.truck_cg_height);
  for (const auto& w : car.wheelsets) body(w, p.wheelset_mass, p.contact.nominal_radius);
  auto height_of = [&](const BodyDofs& b) {
    if (b.dof == car.body.dof) return p.body_cg_height;
    for (const auto& w : car.wheelsets)
      if (b.dof == w.dof) return p.contact.nominal_radius;
    return p.truck_cg_height;
  };
  for (const auto& comp : c.s.components()) {
    if (const auto* rb = dynamic_cast<const RigidBody*>(comp.get())) {
      Eigen::VectorXd r(rb->num_rows());
      rb->residual(c.a->local_state(*rb, t, y, yp), r);
      const BodyDofs& b = rb->body();
      // Local rows in BodyAxis order of the present axes: y, z, roll first for every body.
      const double yb = value(c, y, b.dof[body_y]), zb = height_of(b) + value(c, y, b.dof[body_z]);
      from_bodies += yb * r[1] - zb * r[0] + r[2];
    } else if (const auto* conn = dynamic_cast<const Connector*>(comp.get())) {
      auto axes = [&](const BodyPoint& pt) {
        std::array<double, kBodyAxes> q{};
        for (int ax = 0; ax < kBodyAxes; ++ax)
          if (pt.body.has(ax)) q[static_cast<std::size_t>(ax)] = value(c, y, pt.body.dof[static_cast<std::size_t>(ax)]);
        return q;
      };
      const Eigen::Vector3d ua = point_displacement(conn->point_a(), axes(conn->point_a()));
      const Eigen::Vector3d ub = point_displacement(conn->point_b(), axes(conn->point_b()));
      from_forces += (ub - ua).cross(conn->force(c.a->local_state(*conn, t, y, yp)) * conn->direction()).x();
    }
  }
  for (int slot = 0; slot < 8; ++slot) {
    const WheelRailState st = wheel(c, slot, y, yp);
    const int side = slot % 2 == 0 ? 1 : -1;
    const double yc = side * p.contact.contact_half_distance + st.lateral_displacement;
    const double zc = st.rise + p.contact.geometry->at(st.eta).radius_change;
    from_forces += yc * st.vertical_force - zc * st.lateral_force;
  }
  return {from_bodies - from_forces, scale};
}

// Ramps the load and watches: lift-off of the windward (right, y < 0) wheels, the
// balance, the body's roll.
struct TiltWatch final : Observer {
  const TiltedCar& c;
  double static_windward = 0.0;
  double lift_off = -1.0, worst_balance = 0.0, balance_scale = 1.0, overturned = -1.0;
  double roll_at_lift_off = 0.0, lateral_at_lift_off = 0.0;
  // The derailment monitor watching the same run, and the first accepted step whose body
  // roll is past the monitor's stability angle (an independent record of the same step).
  DerailmentMonitor* monitor = nullptr;
  DerailmentEvent verdict;
  double stability_angle = 0.0, first_step_past = -1.0;
  explicit TiltWatch(const TiltedCar& car) : c(car) {}
  bool on_step(double t, std::span<const double> y) override {
    if (first_step_past < 0.0 && std::abs(value(c, y, c.h.cars[0].body.dof[body_roll])) > stability_angle)
      first_step_past = t;
    return monitor ? monitor->on_step(t, y) : true;
  }
  double windward(std::span<const double> y, std::span<const double> yp) const {
    double n = 0.0;
    for (int slot = 1; slot < 8; slot += 2) n += wheel(c, slot, y, yp).vertical_force;
    return n;
  }
  bool on_output(double t, std::span<const double> y, std::span<const double> yp) override {
    if (monitor) monitor->on_output(t, y, yp);
    if (t == 0.0) static_windward = windward(y, yp);
    const double roll = value(c, y, c.h.cars[0].body.dof[body_roll]);
    if (lift_off < 0.0) {
      const auto [diff, scale] = moment_balance(c, t, y, yp);
      worst_balance = std::max(worst_balance, std::abs(diff));
      balance_scale = scale;
      if (windward(y, yp) <= 1e-3 * static_windward) {
        lift_off = t;
        roll_at_lift_off = roll;
        lateral_at_lift_off = value(c, y, c.h.cars[0].body.dof[body_y]);
      }
    }
    if (overturned < 0.0 && std::abs(roll) > 0.6) overturned = t;  // 34 deg: well past any recovery
    return overturned < 0.0;
  }
};

TiltWatch tilt(TiltedCar& c, RunSummary* out) {
  IdaOptions o;
  o.t_end = kRampTime;
  o.output_interval = 0.02;
  o.rtol = 1e-6;
  o.atol = 1e-8;
  TiltWatch w(c);
  const std::vector<MonitoredCar> cars = monitored_cars(c.h, c.p);
  DerailmentMonitor monitor(*c.a, monitored_wheels(c.h), cars);
  w.monitor = &monitor;
  w.stability_angle = cars[0].stability_angle;
  *out = IdaIntegrator(o).run(*c.a, c.y, c.yp, &w);
  w.verdict = monitor.first_derailment();
  w.monitor = nullptr;
  return w;
}

double rigid_lift_off(const VehicleParameters& p) {
  const double hG = (p.body_mass * p.body_cg_height + 2 * p.truck_mass * p.truck_cg_height +
                     4 * p.wheelset_mass * p.contact.nominal_radius) / p.total_mass();
  return p.contact.contact_half_distance / hG;
}

TEST(CarTilt, LeaningCarLiftsEarlierThanARigidOneAndOverturns) {
  TiltedCar c;
  RunSummary sum;
  const TiltWatch w = tilt(c, &sum);
  ASSERT_GT(w.lift_off, 0.0) << sum.report();
  const double a_lift = kMaxA * w.lift_off / kRampTime, rigid = rigid_lift_off(c.p);
  RecordProperty("lift_off_a_over_g", std::to_string(a_lift));
  RecordProperty("rigid_car_a_over_g", std::to_string(rigid));
  RecordProperty("body_roll_at_lift_off_rad", std::to_string(w.roll_at_lift_off));
  RecordProperty("body_lateral_at_lift_off_m", std::to_string(w.lateral_at_lift_off));
  RecordProperty("worst_moment_balance_relative", std::to_string(w.worst_balance / w.balance_scale));
  RecordProperty("overturned_at_a_over_g", std::to_string(kMaxA * w.overturned / kRampTime));
  // The balance of moments about the rail line holds in the leaning car to the
  // integrator's accuracy at the (interpolated) outputs: measured 6.3e-5 of the weight's
  // moment at rtol 1e-6, 5.1e-5 at 1e-7 and 1.5e-5 at 1e-8. Bound 1e-3; the small-rotation
  // car leaves 3.2e-2 (SmallRotationCarMissesTheOverturningMoment).
  EXPECT_LT(w.worst_balance, 1e-3 * w.balance_scale);
  // The body leans outwards on its suspension before the wheels lift (measured: 108 mm
  // lateral, roll -0.050 rad), so they lift below the rigid car's b / h_G = 0.6215 g:
  // measured 0.598 g (the small-rotation car: 0.621 g, the rigid value, as on main before
  // issue 15). Bound: at least 0.01 g below the rigid value (the output grid resolves
  // 4e-4 g).
  EXPECT_GT(w.lateral_at_lift_off, 0.0);
  EXPECT_LT(a_lift, rigid - 0.01);
  // Once lifted, the car rolls over under a load that keeps growing: it is seen to
  // overturn (the roll passes 0.6 rad) before the ramp's end.
  EXPECT_GT(w.overturned, w.lift_off);
  // The monitor's verdict: overturning of car 1. Its two rules (derailment_monitor.h): one
  // side unloaded for 1 s while the roll grows, or the roll past the static stability
  // angle atan(b / h_G) = 31.9 deg. Here the first fires (measured 30.63 s, 0.7 s after
  // the 1e-3 lift-off seen above; the monitor's "unloaded" is 1 % of the static wheel
  // load), before the roll passes the angle (32.34 s, 0.647 g): the verdict must come
  // after the windward wheels began to unload (1 s before this test's lift-off, at the
  // earliest) and no later than the first step past the angle.
  EXPECT_TRUE(w.verdict.derailed);
  EXPECT_EQ(w.verdict.criterion, DerailmentCriterion::overturning);
  EXPECT_EQ(w.verdict.car, 0);
  EXPECT_EQ(w.verdict.mechanism, DerailmentMode::overturning);
  EXPECT_GT(w.first_step_past, w.lift_off);
  EXPECT_LE(w.verdict.time, w.first_step_past);
  EXPECT_GT(w.verdict.time, w.lift_off - 1.0);
  RecordProperty("overturning_verdict_s", std::to_string(w.verdict.time));
}

TEST(CarTilt, SmallRotationCarMissesTheOverturningMoment) {
  VehicleParameters p;
  p.finite_rotations = false;
  TiltedCar c(p);
  RunSummary sum;
  const TiltWatch w = tilt(c, &sum);
  RecordProperty("small_rotation_worst_moment_balance_relative", std::to_string(w.worst_balance / w.balance_scale));
  RecordProperty("small_rotation_lift_off_a_over_g", std::to_string(kMaxA * w.lift_off / kRampTime));
  // Its lever arms do not turn, so the moment of its forces about the rail line differs
  // from what its bodies need by the P-delta moments of the lean (measured 3.2e-2), and
  // it lifts at the rigid car's value.
  EXPECT_GT(w.worst_balance, 1e-2 * w.balance_scale) << sum.report();
  EXPECT_NEAR(kMaxA * w.lift_off / kRampTime, rigid_lift_off(p), 0.005);
}

}  // namespace
}  // namespace railquake
