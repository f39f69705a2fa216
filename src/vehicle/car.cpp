#include "railquake/vehicle/car.h"

#include <cmath>
#include <stdexcept>

#include "railquake/vehicle/anti_roll_bar.h"

namespace railquake {
namespace {

using Eigen::Vector3d;
const Vector3d kX(1, 0, 0), kY(0, 1, 0), kZ(0, 0, 1);

std::shared_ptr<const ConnectorLaw> spring(double k, double c = 0.0) {
  return std::make_shared<LinearSpringDamperLaw>(k, c);
}

// Adds one connector; points given relative to each body's CG.
void connect(System& s, const std::string& name, const BodyDofs& a, const Vector3d& ra,
             const BodyDofs& b, const Vector3d& rb, const Vector3d& e,
             std::shared_ptr<const ConnectorLaw> law) {
  auto& c = s.add<Connector>(BodyPoint::on(a, ra), BodyPoint::on(b, rb), e, std::move(law));
  c.set_name(name);
}

}  // namespace

bool VehicleParameters::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) { if (error) *error = m; return false; };
  auto pos = [](double x) { return x > 0.0 && std::isfinite(x); };
  auto nonneg = [](double x) { return x >= 0.0 && std::isfinite(x); };
  const std::pair<const char*, double> positives[] = {
      {"body_mass", body_mass}, {"body_roll_inertia", body_roll_inertia},
      {"body_pitch_inertia", body_pitch_inertia}, {"body_yaw_inertia", body_yaw_inertia},
      {"truck_mass", truck_mass}, {"truck_roll_inertia", truck_roll_inertia},
      {"truck_pitch_inertia", truck_pitch_inertia}, {"truck_yaw_inertia", truck_yaw_inertia},
      {"wheelset_mass", wheelset_mass}, {"wheelset_roll_inertia", wheelset_roll_inertia},
      {"wheelset_yaw_inertia", wheelset_yaw_inertia}, {"car_length", car_length},
      {"truck_half_distance", truck_half_distance}, {"half_wheelbase", half_wheelbase},
      {"primary_half_span", primary_half_span}, {"air_spring_half_span", air_spring_half_span},
      {"yaw_damper_half_span", yaw_damper_half_span}, {"body_cg_height", body_cg_height},
      {"truck_cg_height", truck_cg_height}, {"axle_spring_vertical", axle_spring_vertical},
      {"air_spring_vertical", air_spring_vertical}, {"yaw_damping_low", yaw_damping_low},
      {"yaw_damping_knee", yaw_damping_knee}, {"yaw_damper_series_stiffness", yaw_damper_series_stiffness}};
  for (auto [name, v] : positives)
    if (!pos(v)) return fail(std::string(name) + " must be > 0");
  const std::pair<const char*, double> nonnegatives[] = {
      {"wheelset_spin_inertia", wheelset_spin_inertia}, {"air_spring_lateral", air_spring_lateral},
      {"air_spring_longitudinal", air_spring_longitudinal},
      {"air_spring_vertical_damping", air_spring_vertical_damping},
      {"lateral_damping", lateral_damping}, {"yaw_damping_high", yaw_damping_high},
      {"stopper_gap", stopper_gap}, {"axle_damping_vertical", axle_damping_vertical},
      {"axle_box_longitudinal", axle_box_longitudinal}, {"axle_box_lateral", axle_box_lateral},
      {"coupler_lateral", coupler_lateral}, {"coupler_vertical", coupler_vertical},
      {"intercar_yaw_damping", intercar_yaw_damping}, {"air_spring_height", air_spring_height},
      {"lateral_damper_height", lateral_damper_height}, {"stopper_height", stopper_height},
      {"yaw_damper_height", yaw_damper_height}, {"coupler_height", coupler_height},
      {"intercar_damper_half_span", intercar_damper_half_span}};
  for (auto [name, v] : nonnegatives)
    if (!nonneg(v)) return fail(std::string(name) + " must be >= 0");
  if (half_wheelbase >= truck_half_distance) return fail("half_wheelbase must be < truck_half_distance");
  if (2.0 * (truck_half_distance + half_wheelbase) >= car_length)
    return fail("the wheelbase of the car must fit in car_length");
  if (stopper_displacement.size() != stopper_force.size() || stopper_displacement.empty())
    return fail("stopper_displacement and stopper_force must have the same, non-zero length");
  for (std::size_t i = 0; i < stopper_displacement.size(); ++i) {
    if (!(stopper_displacement[i] > stopper_gap)) return fail("stopper_displacement entries must exceed stopper_gap");
    if (i > 0 && !(stopper_displacement[i] > stopper_displacement[i - 1]))
      return fail("stopper_displacement must be strictly increasing");
    if (!(stopper_force[i] >= 0.0)) return fail("stopper_force entries must be >= 0");
  }
  if (air_spring_stops) {
    const struct {
      const char* side;
      double gap;
      const std::vector<double>& stroke;
      const std::vector<double>& force;
    } stops[] = {{"bump", air_spring_bump_gap, air_spring_bump_stroke, air_spring_bump_force},
                 {"rebound", air_spring_rebound_gap, air_spring_rebound_stroke, air_spring_rebound_force}};
    for (const auto& st : stops) {
      const std::string key = std::string("air_spring_") + st.side;
      if (!nonneg(st.gap)) return fail(key + "_gap must be >= 0");
      if (st.stroke.size() != st.force.size() || st.stroke.empty())
        return fail(key + "_stroke and " + key + "_force must have the same, non-zero length");
      for (std::size_t i = 0; i < st.stroke.size(); ++i) {
        if (!(st.stroke[i] > st.gap) || !std::isfinite(st.stroke[i]))
          return fail(key + "_stroke entries must exceed " + key + "_gap");
        if (i > 0 && !(st.stroke[i] > st.stroke[i - 1])) return fail(key + "_stroke must be strictly increasing");
        if (!(st.force[i] > (i > 0 ? st.force[i - 1] : 0.0)) || !std::isfinite(st.force[i]))
          return fail(key + "_force entries must be > 0 and strictly increasing");
      }
    }
  }
  if (!nonneg(anti_roll_bar_stiffness)) return fail("anti_roll_bar_stiffness must be >= 0");
  if (!nonneg(anti_roll_bar_damping)) return fail("anti_roll_bar_damping must be >= 0");
  std::string why;
  if (!contact.IsValid(&why)) return fail("contact: " + why);
  return true;
}

bool TrainSpec::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) { if (error) *error = m; return false; };
  if (cars < 1 || cars > 16) return fail("cars (" + std::to_string(cars) + ") must be in 1..16");
  if (!(speed >= 0.0) || !std::isfinite(speed)) return fail("speed must be >= 0");
  if (speed > kMaxTrainSpeed) return fail("speed must be at most 1000 km/h");
  if (heading != 1 && heading != -1) return fail("heading must be +1 (forward) or -1 (reverse)");
  if (!std::isfinite(x_front)) return fail("x_front must be finite");
  return true;
}

TrainHandles build_train(System& s, const VehicleParameters& p, const TrainSpec& train,
                         std::shared_ptr<const RailInput> rails) {
  TrainRails r;
  r.prescribed = std::move(rails);
  return build_train(s, p, train, r);
}

TrainHandles build_train(System& s, const VehicleParameters& p, const TrainSpec& train,
                         const TrainRails& rails) {
  if (!rails.prescribed) throw std::invalid_argument("train: the rails' prescribed part is missing");
  if (rails.track && rails.deck) throw std::invalid_argument("train: rail beams and deck rails are exclusive");
  if (rails.track && rails.post_derailment)
    throw std::invalid_argument("train: the post-derailment model follows deck rails, not rail beams");
  std::string why;
  if (!p.IsValid(&why)) throw std::invalid_argument("vehicle: " + why);
  if (!train.IsValid(&why)) throw std::invalid_argument("train: " + why);
  const double r0 = p.contact.nominal_radius;
  const double L = p.truck_half_distance, a = p.half_wheelbase;
  const double Hb = p.body_cg_height, HT = p.truck_cg_height;
  const RotationKinematics rotations = p.finite_rotations ? RotationKinematics::finite : RotationKinematics::small;
  TrainHandles out;
  for (int k = 0; k < train.cars; ++k) {
    CarHandles car;
    car.name = "car" + std::to_string(k + 1);
    const std::string& n = car.name;
    // Line position of this car's centre: cars follow the first one.
    const double x_car = train.x_front - train.heading * k * p.car_length;

    car.body = add_body_dofs(s, n + ".body", "y z roll pitch yaw", rotations);
    RigidBodyProperties body{p.body_mass, p.body_roll_inertia, p.body_pitch_inertia, p.body_yaw_inertia};
    s.add<RigidBody>(car.body, body).set_name(n + ".body");
    for (int j = 0; j < 2; ++j) {
      const std::string tn = n + ".truck" + std::to_string(j + 1);
      car.trucks[j] = add_body_dofs(s, tn, "y z roll pitch yaw", rotations);
      RigidBodyProperties truck{p.truck_mass, p.truck_roll_inertia, p.truck_pitch_inertia, p.truck_yaw_inertia};
      s.add<RigidBody>(car.trucks[j], truck).set_name(tn);
    }
    for (int i = 0; i < 4; ++i) {
      const std::string wn = n + ".ws" + std::to_string(i + 1);
      car.wheelsets[i] = add_body_dofs(s, wn, "y z roll yaw", rotations);
      RigidBodyProperties ws;
      ws.mass = p.wheelset_mass;
      ws.roll_inertia = p.wheelset_roll_inertia;
      ws.yaw_inertia = p.wheelset_yaw_inertia;
      ws.spin_inertia = p.wheelset_spin_inertia;
      ws.spin_rate = wheelset_spin_rate(train.speed, r0);
      s.add<RigidBody>(car.wheelsets[i], ws).set_name(wn);
    }

    auto yaw_damper = std::make_shared<MaxwellLaw>(
        p.yaw_damper_series_stiffness,
        PiecewiseLinearCurve::bilinear(p.yaw_damping_low, p.yaw_damping_knee, p.yaw_damping_high));
    auto stopper = std::make_shared<StopperLaw>(
        StopperLaw::table(p.stopper_gap, p.stopper_displacement, p.stopper_force));
    // Stroke stops beside each vertical air spring, measured from the static, levelled
    // elongation (car.h): the stops' clearances hold whatever the body's weight.
    std::shared_ptr<const ConnectorLaw> stroke_stop;
    if (p.air_spring_stops) {
      stroke_stop = std::make_shared<StrokeStopLaw>(
          p.air_spring_static_elongation(kStandardGravity),
          StrokeStop::table(p.air_spring_bump_gap, p.air_spring_bump_stroke, p.air_spring_bump_force),
          StrokeStop::table(p.air_spring_rebound_gap, p.air_spring_rebound_stroke, p.air_spring_rebound_force));
    }
    for (int j = 0; j < 2; ++j) {
      const double xt = j == 0 ? L : -L;  // front truck first
      const BodyDofs& tr = car.trucks[j];
      const std::string tn = n + ".truck" + std::to_string(j + 1);
      // Secondary suspension (body - truck): air springs, yaw dampers at each side.
      for (int side : {1, -1}) {
        const std::string sn = side > 0 ? "left" : "right";
        const Vector3d rb(xt, side * p.air_spring_half_span, p.air_spring_height - Hb);
        const Vector3d rt(0, side * p.air_spring_half_span, p.air_spring_height - HT);
        connect(s, tn + ".air_spring_z." + sn, car.body, rb, tr, rt, kZ,
                spring(p.air_spring_vertical, p.air_spring_vertical_damping));
        if (stroke_stop) connect(s, tn + ".air_spring_stop." + sn, car.body, rb, tr, rt, kZ, stroke_stop);
        connect(s, tn + ".air_spring_y." + sn, car.body, rb, tr, rt, kY, spring(p.air_spring_lateral));
        connect(s, tn + ".air_spring_x." + sn, car.body, rb, tr, rt, kX, spring(p.air_spring_longitudinal));
        const Vector3d yb(xt, side * p.yaw_damper_half_span, p.yaw_damper_height - Hb);
        const Vector3d yt(0, side * p.yaw_damper_half_span, p.yaw_damper_height - HT);
        connect(s, tn + ".yaw_damper." + sn, car.body, yb, tr, yt, kX, yaw_damper);
      }
      if (p.anti_roll_bar_stiffness > 0.0 || p.anti_roll_bar_damping > 0.0) {
        s.add<AntiRollBar>(car.body, tr, p.anti_roll_bar_stiffness, p.anti_roll_bar_damping)
            .set_name(tn + ".anti_roll_bar");
      }
      const Vector3d lb(xt, 0, p.lateral_damper_height - Hb), lt(0, 0, p.lateral_damper_height - HT);
      connect(s, tn + ".lateral_damper", car.body, lb, tr, lt, kY, spring(0.0, p.lateral_damping));
      const Vector3d sb(xt, 0, p.stopper_height - Hb), st(0, 0, p.stopper_height - HT);
      connect(s, tn + ".lateral_stopper", car.body, sb, tr, st, kY, stopper);
      // Primary suspension (truck - wheelset): axle springs, dampers, axle-box stiffness.
      for (int w = 0; w < 2; ++w) {
        const int i = 2 * j + w;
        const double xw = w == 0 ? a : -a;
        const BodyDofs& ws = car.wheelsets[i];
        const std::string wn = n + ".ws" + std::to_string(i + 1);
        for (int side : {1, -1}) {
          const std::string sn = side > 0 ? "left" : "right";
          const Vector3d rt(xw, side * p.primary_half_span, r0 - HT);
          const Vector3d rw(0, side * p.primary_half_span, 0);
          connect(s, wn + ".axle_spring_z." + sn, tr, rt, ws, rw, kZ,
                  spring(p.axle_spring_vertical, p.axle_damping_vertical));
          connect(s, wn + ".axle_box_y." + sn, tr, rt, ws, rw, kY, spring(p.axle_box_lateral));
          connect(s, wn + ".axle_box_x." + sn, tr, rt, ws, rw, kX, spring(p.axle_box_longitudinal));
        }
        // The two wheels of this wheelset on the rails.
        const WheelsetDofs wd{ws.dof[body_y], ws.dof[body_z], ws.dof[body_roll], ws.dof[body_yaw]};
        const double x_wheel = x_car + train.heading * (xt + xw);
        for (int side : {1, -1}) {
          const WheelPath path{x_wheel, train.speed, train.heading, train.t0};
          WheelRailContact* c = nullptr;
          if (rails.track) {
            c = &s.add<WheelRailContact>(wd, side, path, p.contact, rails.prescribed, rails.track);
          } else if (rails.deck) {
            c = &s.add<WheelRailContact>(wd, side, path, p.contact, rails.prescribed, rails.deck);
          } else {
            c = &s.add<WheelRailContact>(wd, side, path, p.contact, rails.prescribed);
          }
          const std::string cn = wn + (side > 0 ? ".left" : ".right");
          c->set_name(cn);
          const int slot = 2 * i + (side > 0 ? 0 : 1);
          car.wheels[slot] = c;
          if (rails.post_derailment) {
            auto& pd = s.add<PostDerailmentContact>(wd, side, path, *rails.post_derailment,
                                                    rails.prescribed, rails.deck);
            pd.set_name(cn + ".post");
            pd.set_active(false);  // until this wheel derails
            car.post[slot] = &pd;
            WheelRailContact::DerailSwitch sw;
            sw.enabled = true;
            PostDerailmentContact* target = &pd;
            sw.on_derail = [target](double) { target->set_active(true); };
            c->set_derail_switch(std::move(sw));
          }
        }
      }
    }
    out.cars.push_back(car);
  }
  // Couplers: rear end of car k to the front end of car k+1; free longitudinally.
  for (int k = 0; k + 1 < train.cars; ++k) {
    const BodyDofs& front = out.cars[k].body;
    const BodyDofs& rear = out.cars[k + 1].body;
    const double half = 0.5 * p.car_length;
    const std::string cn = "coupler" + std::to_string(k + 1);
    const Vector3d rf(-half, 0, p.coupler_height - Hb), rr(half, 0, p.coupler_height - Hb);
    connect(s, cn + ".y", front, rf, rear, rr, kY, spring(p.coupler_lateral));
    connect(s, cn + ".z", front, rf, rear, rr, kZ, spring(p.coupler_vertical));
    for (int side : {1, -1}) {
      const Vector3d df(-half, side * p.intercar_damper_half_span, p.coupler_height - Hb);
      const Vector3d dr(half, side * p.intercar_damper_half_span, p.coupler_height - Hb);
      connect(s, cn + ".yaw_damper." + (side > 0 ? "left" : "right"), front, df, rear, dr, kX,
              spring(0.0, p.intercar_yaw_damping));
    }
  }
  return out;
}

void static_initial_guess(const Assembler& a, const VehicleParameters& p, const TrainHandles& train,
                          std::span<double> y) {
  const double g = kStandardGravity;
  const double wheel_load = p.static_wheel_load(g);
  const double hertz = p.contact.hertz_G * std::pow(wheel_load, 2.0 / 3.0);
  // Per axle box: the body and trucks; per air spring: the body.
  const double primary = (p.body_mass + 2 * p.truck_mass) * g / 8.0 / p.axle_spring_vertical;
  const double secondary = p.body_mass * g / 4.0 / p.air_spring_vertical;
  for (const auto& car : train.cars) {
    for (const auto& ws : car.wheelsets) y[a.q_index(ws.dof[body_z])] = -hertz;
    for (const auto& tr : car.trucks) y[a.q_index(tr.dof[body_z])] = -hertz - primary;
    y[a.q_index(car.body.dof[body_z])] = -hertz - primary - secondary;
  }
}

StaticOptions train_static_options() {
  StaticOptions o;
  o.jacobian_shift = 1.0;
  return o;
}

RunSummary solve_train_static(Assembler& a, const VehicleParameters& vehicle, const TrainHandles& train,
                              std::span<double> y, std::span<double> yp, const StaticOptions& options) {
  static_initial_guess(a, vehicle, train, y);
  return solve_static_equilibrium(a, options, y, yp);
}

}  // namespace railquake
