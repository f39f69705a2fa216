#include "railquake/analysis/derailment_monitor.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace railquake {

const char* to_string(DerailmentMode m) {
  switch (m) {
    case DerailmentMode::none: return "none";
    case DerailmentMode::lower_centre_rolling: return "lower_centre_rolling";
    case DerailmentMode::upper_centre_rolling: return "upper_centre_rolling";
  }
  return "?";
}

std::vector<MonitoredWheel> monitored_wheels(const TrainHandles& train) {
  std::vector<MonitoredWheel> wheels;
  for (std::size_t c = 0; c < train.cars.size(); ++c) {
    for (const WheelRailContact* w : train.cars[c].wheels) {
      wheels.push_back({w, static_cast<int>(c), w->name()});
    }
  }
  return wheels;
}

std::vector<MonitoredCar> monitored_cars(const TrainHandles& train) {
  std::vector<MonitoredCar> cars;
  for (const CarHandles& car : train.cars) {
    cars.push_back({car.body.dof[body_y], car.body.dof[body_roll], car.name});
  }
  return cars;
}

bool DerailmentMonitorOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) { if (error) *error = m; return false; };
  if (!(lateral_limit > 0.0) || !std::isfinite(lateral_limit)) return fail("lateral_limit must be > 0");
  if (!(rise_limit > 0.0) || !std::isfinite(rise_limit)) return fail("rise_limit must be > 0");
  if (!(mode_window > 0.0) || !std::isfinite(mode_window)) return fail("mode_window must be > 0");
  if (!(quotient_min_load >= 0.0) || !std::isfinite(quotient_min_load)) return fail("quotient_min_load must be >= 0");
  return true;
}

DerailmentMonitor::DerailmentMonitor(Assembler& assembler, std::vector<MonitoredWheel> wheels,
                                     std::vector<MonitoredCar> cars,
                                     DerailmentMonitorOptions options)
    : a_(assembler), wheels_(std::move(wheels)), cars_(std::move(cars)), o_(options),
      maxima_(wheels_.size()), last_(wheels_.size()),
      zeros_(static_cast<std::size_t>(assembler.size()), 0.0), history_(cars_.size()),
      car_events_(cars_.size()) {
  std::string why;
  if (!o_.IsValid(&why)) throw std::invalid_argument("derailment monitor: " + why);
  for (const auto& w : wheels_) {
    if (!w.contact) throw std::invalid_argument("derailment monitor: a wheel without contact");
    if (w.car < 0 || w.car >= static_cast<int>(cars_.size()))
      throw std::invalid_argument("derailment monitor: wheel '" + w.label + "' names no car");
  }
}

bool DerailmentMonitor::on_output(double, std::span<const double>, std::span<const double>) {
  return true;  // criteria are checked on every accepted step, not only on the output grid
}

bool DerailmentMonitor::on_step(double t, std::span<const double> y) { return check(t, y); }

bool DerailmentMonitor::check(double t, std::span<const double> y) {
  for (std::size_t c = 0; c < cars_.size(); ++c) {
    auto& h = history_[c];
    h.push_back({t, y[a_.q_index(cars_[c].body_lateral)], y[a_.q_index(cars_[c].body_roll)]});
    while (!h.empty() && h.front().t < t - o_.mode_window) h.pop_front();
  }
  for (std::size_t i = 0; i < wheels_.size(); ++i) {
    const WheelRailState s = wheels_[i].contact->state(a_.local_state(*wheels_[i].contact, t, y, zeros_));
    last_[i] = s;
    WheelMaxima& m = maxima_[i];
    m.lateral_displacement = std::max(m.lateral_displacement, std::abs(s.lateral_displacement));
    m.rise = std::max(m.rise, s.rise);
    m.derailment_quotient = std::max(m.derailment_quotient, s.derailment_quotient(o_.quotient_min_load));
    m.flange_force = std::max(m.flange_force, s.flange_force);
    m.normal_force = std::max(m.normal_force, s.normal_force);
    if (m.rise_exceeded_at < 0.0 && s.rise > o_.rise_limit) m.rise_exceeded_at = t;
    if (m.derailed_at < 0.0 && std::abs(s.lateral_displacement) > o_.lateral_limit) {
      m.derailed_at = t;
      const int car = wheels_[i].car;
      DerailmentEvent& ce = car_events_[static_cast<std::size_t>(car)];
      if (!ce.derailed) {
        ce.derailed = true;
        ce.time = t;
        ce.wheel = static_cast<int>(i);
        ce.car = car;
        // Phase of body lateral displacement and roll over the window (trapezoid weights
        // are not needed for a sign: samples are the accepted steps).
        double syr = 0.0, syy = 0.0, srr = 0.0;
        for (const auto& p : history_[static_cast<std::size_t>(car)]) {
          syr += p.y * p.roll;
          syy += p.y * p.y;
          srr += p.roll * p.roll;
        }
        ce.correlation = (syy > 0.0 && srr > 0.0) ? syr / std::sqrt(syy * srr) : 0.0;
        ce.mode = syr < 0.0 ? DerailmentMode::lower_centre_rolling
                            : DerailmentMode::upper_centre_rolling;
        if (!event_.derailed) event_ = ce;
      }
    }
  }
  return !(o_.stop_at_derailment && event_.derailed);
}

std::string DerailmentMonitor::report() const {
  std::ostringstream s;
  if (event_.derailed) {
    s << "derailment at t = " << event_.time << " s, wheel " << wheels_[event_.wheel].label
      << " (car " << cars_[event_.car].label << "), mode " << to_string(event_.mode)
      << " (correlation of body y and roll " << event_.correlation << ")\n";
  } else {
    s << "no derailment\n";
  }
  s << "wheel  max|lateral| [mm]  max rise [mm]  max Q/P  max flange [kN]\n";
  for (std::size_t i = 0; i < wheels_.size(); ++i) {
    const auto& m = maxima_[i];
    s << wheels_[i].label << "  " << 1e3 * m.lateral_displacement << "  " << 1e3 * m.rise << "  "
      << m.derailment_quotient << "  " << 1e-3 * m.flange_force << "\n";
  }
  return s.str();
}

}  // namespace railquake
