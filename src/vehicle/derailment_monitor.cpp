#include "railquake/vehicle/derailment_monitor.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace railquake {

const char* to_string(DerailmentMode m) {
  switch (m) {
    case DerailmentMode::none: return "none";
    case DerailmentMode::lower_centre_rolling: return "lower_centre_rolling";
    case DerailmentMode::upper_centre_rolling: return "upper_centre_rolling";
    case DerailmentMode::rocking: return "rocking";
    case DerailmentMode::flange_climb: return "flange_climb";
    case DerailmentMode::jump_up: return "jump_up";
    case DerailmentMode::overturning: return "overturning";
  }
  return "?";
}

const char* to_string(DerailmentCriterion c) {
  switch (c) {
    case DerailmentCriterion::none: return "none";
    case DerailmentCriterion::lateral: return "lateral";
    case DerailmentCriterion::climb_over: return "climb_over";
    case DerailmentCriterion::overturning: return "overturning";
  }
  return "?";
}

double combined_cg_height(const VehicleParameters& p) {
  const double r0 = p.contact.nominal_radius;
  const double moment = p.body_mass * p.body_cg_height + 2.0 * p.truck_mass * p.truck_cg_height +
                        4.0 * p.wheelset_mass * r0;
  return moment / p.total_mass();
}

double static_stability_angle(const VehicleParameters& p) {
  return std::atan2(p.contact.contact_half_distance, combined_cg_height(p));
}

std::vector<MonitoredWheel> monitored_wheels(const TrainHandles& train) {
  std::vector<MonitoredWheel> wheels;
  for (std::size_t c = 0; c < train.cars.size(); ++c) {
    const CarHandles& car = train.cars[c];
    for (std::size_t k = 0; k < car.wheels.size(); ++k) {
      const WheelRailContact* w = car.wheels[k];
      wheels.push_back({w, car.post[k], static_cast<int>(c), w->name()});
    }
  }
  return wheels;
}

std::vector<MonitoredCar> monitored_cars(const TrainHandles& train, const VehicleParameters& vehicle) {
  std::vector<MonitoredCar> cars;
  const double angle = static_stability_angle(vehicle);
  for (const CarHandles& car : train.cars) {
    MonitoredCar m;
    m.body_lateral = car.body.dof[body_y];
    m.body_roll = car.body.dof[body_roll];
    for (const BodyDofs& ws : car.wheelsets)
      if (ws.has(body_roll)) m.wheelset_roll.push_back(ws.dof[body_roll]);
    m.stability_angle = angle;
    m.label = car.name;
    cars.push_back(std::move(m));
  }
  return cars;
}

bool DerailmentMonitorOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) { if (error) *error = m; return false; };
  auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  auto non_negative = [](double v) { return v >= 0.0 && std::isfinite(v); };
  if (!positive(lateral_limit)) return fail("lateral_limit must be > 0");
  if (!positive(rise_limit)) return fail("rise_limit must be > 0");
  if (!positive(mode_window)) return fail("mode_window must be > 0");
  if (!non_negative(quotient_min_load)) return fail("quotient_min_load must be >= 0");
  if (!non_negative(unloaded_load)) return fail("unloaded_load must be >= 0");
  if (!positive(overturning_time)) return fail("overturning_time must be > 0");
  if (!non_negative(roll_hysteresis)) return fail("roll_hysteresis must be >= 0");
  if (!non_negative(climb_contact_time)) return fail("climb_contact_time must be >= 0");
  if (!positive(climb_quotient)) return fail("climb_quotient must be > 0");
  if (!positive(lift_window)) return fail("lift_window must be > 0");
  return true;
}

DerailmentMonitor::DerailmentMonitor(Assembler& assembler, std::vector<MonitoredWheel> wheels,
                                     std::vector<MonitoredCar> cars,
                                     DerailmentMonitorOptions options)
    : a_(assembler), wheels_(std::move(wheels)), cars_(std::move(cars)), o_(options),
      maxima_(wheels_.size()), car_maxima_(cars_.size()), last_(wheels_.size()),
      zeros_(static_cast<std::size_t>(assembler.size()), 0.0), history_(cars_.size()),
      car_events_(cars_.size()), track_(wheels_.size()), car_track_(cars_.size()),
      car_wheels_(cars_.size()), loads_(wheels_.size(), 0.0), body_(cars_.size()),
      wheelset_roll_(cars_.size(), 0.0) {
  std::string why;
  if (!o_.IsValid(&why)) throw std::invalid_argument("derailment monitor: " + why);
  for (std::size_t i = 0; i < wheels_.size(); ++i) {
    const auto& w = wheels_[i];
    if (!w.contact) throw std::invalid_argument("derailment monitor: a wheel without contact");
    if (w.car < 0 || w.car >= static_cast<int>(cars_.size()))
      throw std::invalid_argument("derailment monitor: wheel '" + w.label + "' names no car");
    car_wheels_[static_cast<std::size_t>(w.car)].push_back(static_cast<int>(i));
  }
  for (const auto& c : cars_)
    if (!(c.stability_angle > 0.0))
      throw std::invalid_argument("derailment monitor: car '" + c.label + "' has a stability angle <= 0");
}

bool DerailmentMonitor::on_output(double, std::span<const double>, std::span<const double>) {
  return true;  // criteria are checked on every accepted step, not only on the output grid
}

bool DerailmentMonitor::on_step(double t, std::span<const double> y) { return check(t, y); }

bool DerailmentMonitor::check(double t, std::span<const double> y) {
  // Into members sized at construction: no allocation per step.
  std::vector<WheelRailState>& states = last_;
  std::vector<double>& loads = loads_;
  for (std::size_t i = 0; i < wheels_.size(); ++i) {
    const MonitoredWheel& w = wheels_[i];
    states[i] = w.contact->state(a_.local_state(*w.contact, t, y, zeros_));
    if (!w.contact->derailed()) {
      loads[i] = states[i].vertical_force;
    } else if (w.post) {
      loads[i] = w.post->state(a_.local_state(*w.post, t, y, zeros_)).vertical_force;
    } else {
      loads[i] = 0.0;  // switched off with nothing to carry it
    }
  }
  for (std::size_t c = 0; c < cars_.size(); ++c) {
    body_[c] = {y[a_.q_index(cars_[c].body_lateral)], y[a_.q_index(cars_[c].body_roll)]};
    wheelset_roll_[c] = 0.0;
    for (DofId d : cars_[c].wheelset_roll)
      wheelset_roll_[c] = std::max(wheelset_roll_[c], std::abs(y[a_.q_index(d)]));
  }
  return check_states(t, states, loads, body_, wheelset_roll_);  // states is last_ itself
}

bool DerailmentMonitor::check_states(double t, const std::vector<WheelRailState>& states,
                                     const std::vector<double>& loads,
                                     const std::vector<std::array<double, 2>>& body,
                                     const std::vector<double>& wheelset_roll) {
  if (states.size() != wheels_.size() || loads.size() != wheels_.size() ||
      body.size() != cars_.size() || wheelset_roll.size() != cars_.size())
    throw std::invalid_argument("derailment monitor: check_states with the wrong sizes");
  const double dt = any_step_ ? t - prev_t_ : 0.0;
  for (std::size_t c = 0; c < cars_.size(); ++c) {
    auto& h = history_[c];
    h.push_back({t, body[c][0], body[c][1]});
    while (!h.empty() && h.front().t < t - o_.mode_window) h.pop_front();
    CarMaxima& cm = car_maxima_[c];
    cm.body_roll = std::max(cm.body_roll, std::abs(body[c][1]));
    cm.wheelset_roll = std::max(cm.wheelset_roll, wheelset_roll[c]);
  }

  // Wheel bookkeeping first (the mechanism rules read it), then the criteria.
  for (std::size_t i = 0; i < wheels_.size(); ++i) {
    const WheelRailState& s = states[i];
    if (&states != &last_) last_[i] = s;
    WheelMaxima& m = maxima_[i];
    WheelTrack& w = track_[i];
    const double qp = s.derailment_quotient(o_.quotient_min_load);
    m.lateral_displacement = std::max(m.lateral_displacement, std::abs(s.lateral_displacement));
    m.rise = std::max(m.rise, s.rise);
    m.derailment_quotient = std::max(m.derailment_quotient, qp);
    m.flange_force = std::max(m.flange_force, s.flange_force);
    m.normal_force = std::max(m.normal_force, s.normal_force);
    m.min_vertical_force = std::min(m.min_vertical_force, loads[i]);
    const bool above = s.rise > o_.rise_limit;
    if (any_step_) m.time_above_rise_limit += 0.5 * dt * ((w.above ? 1.0 : 0.0) + (above ? 1.0 : 0.0));
    if (above && !w.above) w.rise_start = t;
    w.above = above;
    if (m.rise_exceeded_at < 0.0 && above) m.rise_exceeded_at = t;
    // Flange episodes (only while the wheel is on its rail: after the switch the flange
    // state of the running contact means nothing).
    if (s.flange_contact && !wheels_[i].contact->derailed()) {
      if (w.flange_start < 0.0) {
        w.flange_start = t;
        w.flange_quotient = 0.0;
      }
      w.flange_quotient = std::max(w.flange_quotient, qp);
      if (t - w.flange_start >= o_.climb_contact_time) {
        w.sustained_flange_seen = t;
        if (w.flange_quotient >= o_.climb_quotient) {
          w.climb_flange_start = w.flange_start;
          w.climb_flange_seen = t;
        }
      }
    } else {
      w.flange_start = -1.0;
    }
  }
  // Free lifts per car and side: a wheel of side S carries nothing and has no flange contact
  // while every wheel of the other side carries more than unloaded_load.
  for (std::size_t c = 0; c < cars_.size(); ++c) {
    std::array<bool, 2> free_lift{false, false}, all_loaded{true, true}, all_unloaded{true, true};
    std::array<bool, 2> has{false, false};
    for (int i : car_wheels_[c]) {
      const int side = wheels_[static_cast<std::size_t>(i)].contact->side() > 0 ? 0 : 1;
      const bool loaded = loads[static_cast<std::size_t>(i)] > o_.unloaded_load;
      has[side] = true;
      if (loaded) all_unloaded[side] = false;
      else all_loaded[side] = false;
      if (!loaded && !states[static_cast<std::size_t>(i)].flange_contact) free_lift[side] = true;
    }
    CarTrack& ct = car_track_[c];
    for (int side = 0; side < 2; ++side)
      if (free_lift[side] && has[1 - side] && all_loaded[1 - side]) ct.free_lift[side] = t;

    // Overturning (b): one side unloaded, the roll lifting it and growing.
    const double roll = body[c][1], abs_roll = std::abs(roll);
    bool overturned = abs_roll > cars_[c].stability_angle;
    for (int side = 0; side < 2; ++side) {
      const bool lifting = side == 0 ? roll > 0.0 : roll < 0.0;
      if (!(has[side] && all_unloaded[side] && lifting)) {
        ct.unloaded_since[side] = -1.0;
        continue;
      }
      if (ct.unloaded_since[side] < 0.0 || abs_roll < ct.roll_peak[side] - o_.roll_hysteresis) {
        ct.unloaded_since[side] = t;  // a new episode (or the roll fell back: start again)
        ct.roll_start[side] = ct.roll_peak[side] = abs_roll;
        continue;
      }
      ct.roll_peak[side] = std::max(ct.roll_peak[side], abs_roll);
      if (t - ct.unloaded_since[side] >= o_.overturning_time && abs_roll > ct.roll_start[side])
        overturned = true;
    }
    DerailmentEvent& ce = car_events_[c];
    if (overturned && !ce.derailed) {
      // The verdict wheel: the car's wheel with the largest rise (of the lifted side).
      int best = -1;
      for (int i : car_wheels_[c])
        if (best < 0 || states[static_cast<std::size_t>(i)].rise > states[static_cast<std::size_t>(best)].rise)
          best = i;
      record_verdict(ce, t, best, static_cast<int>(c), DerailmentCriterion::overturning);
    }
  }

  for (std::size_t i = 0; i < wheels_.size(); ++i) {
    const WheelRailState& s = states[i];
    WheelMaxima& m = maxima_[i];
    const int car = wheels_[i].car;
    // climb_over: the switch fired in the previous accept_step, at its own time.
    if (m.climbed_over_at < 0.0 && wheels_[i].contact->derailed()) {
      m.climbed_over_at = wheels_[i].contact->derailed_at();
      if (!m.verdict.derailed)
        record_verdict(m.verdict, m.climbed_over_at, static_cast<int>(i), car, DerailmentCriterion::climb_over);
    }
    if (m.derailed_at < 0.0 && std::abs(s.lateral_displacement) > o_.lateral_limit) {
      m.derailed_at = t;
      if (!m.verdict.derailed)
        record_verdict(m.verdict, t, static_cast<int>(i), car, DerailmentCriterion::lateral);
    }
    DerailmentEvent& ce = car_events_[static_cast<std::size_t>(car)];
    // The car's first verdict: a climb-over seen now carries the earlier time of its switch
    // and so can precede a verdict recorded at this step.
    if (m.verdict.derailed && (!ce.derailed || m.verdict.time < ce.time)) ce = m.verdict;
  }
  for (const DerailmentEvent& ce : car_events_)
    if (ce.derailed && (!event_.derailed || ce.time < event_.time)) event_ = ce;
  prev_t_ = t;
  any_step_ = true;
  return !(o_.stop_at_derailment && event_.derailed);
}

void DerailmentMonitor::record_verdict(DerailmentEvent& e, double t, int wheel, int car,
                                       DerailmentCriterion c) {
  e.derailed = true;
  e.time = t;
  e.wheel = wheel;
  e.car = car;
  e.criterion = c;
  // Phase of body lateral displacement and roll over the window (the samples are the
  // accepted steps; trapezoid weights are not needed for a sign).
  double syr = 0.0, syy = 0.0, srr = 0.0;
  for (const auto& p : history_[static_cast<std::size_t>(car)]) {
    syr += p.y * p.roll;
    syy += p.y * p.y;
    srr += p.roll * p.roll;
  }
  e.correlation = (syy > 0.0 && srr > 0.0) ? syr / std::sqrt(syy * srr) : 0.0;
  e.mode = syr < 0.0 ? DerailmentMode::lower_centre_rolling : DerailmentMode::upper_centre_rolling;
  e.mechanism = mechanism(t, wheel, car, c, e.mode);
  if (e.mechanism == DerailmentMode::none) e.mechanism = e.mode;
}

DerailmentMode DerailmentMonitor::mechanism(double t, int wheel, int car, DerailmentCriterion c,
                                            DerailmentMode phase) const {
  if (c == DerailmentCriterion::overturning) return DerailmentMode::overturning;
  const CarTrack& ct = car_track_[static_cast<std::size_t>(car)];
  if (phase == DerailmentMode::lower_centre_rolling && ct.free_lift[0] >= 0.0 && ct.free_lift[1] >= 0.0 && ct.free_lift[0] >= t - o_.lift_window &&
      ct.free_lift[1] >= t - o_.lift_window)
    return DerailmentMode::rocking;
  if (wheel < 0) return DerailmentMode::none;
  const WheelTrack& w = track_[static_cast<std::size_t>(wheel)];
  const double t_rise = w.rise_start >= 0.0 && w.rise_start <= t ? w.rise_start : t;
  if (w.climb_flange_start >= 0.0 && w.climb_flange_start <= t_rise &&
      w.climb_flange_seen >= t_rise - o_.mode_window)
    return DerailmentMode::flange_climb;
  if (w.rise_start >= 0.0 && w.sustained_flange_seen < t_rise - o_.mode_window) return DerailmentMode::jump_up;
  return DerailmentMode::none;  // the phase mode
}

std::string DerailmentMonitor::report() const {
  std::ostringstream s;
  if (event_.derailed) {
    s << "derailment at t = " << event_.time << " s, criterion " << to_string(event_.criterion)
      << ", wheel " << (event_.wheel >= 0 ? wheels_[event_.wheel].label : std::string("-"))
      << " (car " << cars_[event_.car].label << "), mode " << to_string(event_.mode)
      << ", mechanism " << to_string(event_.mechanism)
      << " (correlation of body y and roll " << event_.correlation << ")\n";
  } else {
    s << "no derailment\n";
  }
  s << "wheel  max|lateral| [mm]  max rise [mm]  above flange [s]  max Q/P  max flange [kN]  min load [kN]\n";
  for (std::size_t i = 0; i < wheels_.size(); ++i) {
    const auto& m = maxima_[i];
    s << wheels_[i].label << "  " << 1e3 * m.lateral_displacement << "  " << 1e3 * m.rise << "  "
      << m.time_above_rise_limit << "  " << m.derailment_quotient << "  " << 1e-3 * m.flange_force
      << "  " << 1e-3 * m.min_vertical_force << "\n";
  }
  for (std::size_t c = 0; c < cars_.size(); ++c)
    s << cars_[c].label << ": max |body roll| " << car_maxima_[c].body_roll << " rad, max |wheelset roll| "
      << car_maxima_[c].wheelset_roll << " rad\n";
  return s.str();
}

}  // namespace railquake
