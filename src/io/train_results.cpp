#include "railquake/io/train_results.h"

#include <cmath>
#include <cstdio>

namespace railquake {
namespace {

class WheelColumns final : public HistoryColumns {
 public:
  WheelColumns(Assembler& assembler, const TrainHandles& train) : a_(assembler) {
    for (const CarHandles& car : train.cars) {
      for (const WheelRailContact* w : car.wheels) {
        wheels_.push_back(w);
        names_.push_back(w->name() + ".lateral");
        names_.push_back(w->name() + ".rise");
      }
    }
  }
  const std::vector<std::string>& names() const override { return names_; }
  void values(double t, std::span<const double> y, std::span<const double> yp,
              std::span<double> out) override {
    for (std::size_t i = 0; i < wheels_.size(); ++i) {
      const WheelRailState s = wheels_[i]->state(a_.local_state(*wheels_[i], t, y, yp));
      out[2 * i] = s.lateral_displacement;
      out[2 * i + 1] = s.rise;
    }
  }

 private:
  Assembler& a_;
  std::vector<const WheelRailContact*> wheels_;
  std::vector<std::string> names_;
};

std::string time_or_null(double t) { return t < 0.0 ? "null" : json_number(t); }

std::string hash_text(std::uint64_t h) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace

bool ObserverChain::on_output(double t, std::span<const double> y, std::span<const double> yp) {
  bool go_on = true;
  for (Observer* o : observers_) go_on = o->on_output(t, y, yp) && go_on;
  return go_on;
}

bool ObserverChain::on_step(double t, std::span<const double> y) {
  bool go_on = true;
  for (Observer* o : observers_) go_on = o->on_step(t, y) && go_on;
  return go_on;
}

std::shared_ptr<HistoryColumns> make_wheel_history_columns(Assembler& assembler,
                                                           const TrainHandles& train) {
  return std::make_shared<WheelColumns>(assembler, train);
}

std::string train_summary_json(const ModelTrain& train, const DerailmentMonitor& monitor) {
  const DerailmentMonitorOptions& o = train.monitor;
  std::string j = "{";
  j += "\"vehicle_file\": " + (train.vehicle_file.empty() ? "null" : json_string(train.vehicle_file));
  j += ", \"vehicle_hash\": " +
       (train.vehicle_file.empty() ? std::string("null") : json_string(hash_text(train.vehicle_hash)));
  j += ", \"cars\": " + std::to_string(train.spec.cars);
  j += ", \"speed\": " + json_number(train.spec.speed);
  j += ", \"direction\": " + json_string(train.spec.heading > 0 ? "forward" : "reverse");
  j += ",\n    \"monitor\": {\"lateral_limit\": " + json_number(o.lateral_limit) +
       ", \"rise_limit\": " + json_number(o.rise_limit) +
       ", \"mode_window\": " + json_number(o.mode_window) +
       ", \"quotient_min_load\": " + json_number(o.quotient_min_load) +
       ", \"stop_at_derailment\": " + (o.stop_at_derailment ? "true" : "false") + "}";
  j += ",\n    \"wheels\": [";
  const auto& wheels = monitor.wheels();
  const auto& maxima = monitor.wheel_maxima();
  for (std::size_t i = 0; i < wheels.size(); ++i) {
    const WheelMaxima& m = maxima[i];
    j += i == 0 ? "\n      " : ",\n      ";
    j += "{\"label\": " + json_string(wheels[i].label) +
         ", \"max_lateral_displacement\": " + json_number(m.lateral_displacement) +
         ", \"max_rise\": " + json_number(m.rise) +
         ", \"max_Q_over_P\": " + json_number(m.derailment_quotient) +
         ", \"max_flange_force\": " + json_number(m.flange_force) +
         ", \"max_normal_force\": " + json_number(m.normal_force) +
         ", \"derailed_at\": " + time_or_null(m.derailed_at) +
         ", \"rise_exceeded_at\": " + time_or_null(m.rise_exceeded_at) +
         ", \"climbed_over_at\": " + time_or_null(m.climbed_over_at) +
         ", \"time_above_rise_limit\": " + json_number(m.time_above_rise_limit) +
         ", \"min_vertical_force\": " +
         (std::isfinite(m.min_vertical_force) ? json_number(m.min_vertical_force) : std::string("null")) + "}";
  }
  j += "]";
  const DerailmentEvent& e = monitor.first_derailment();
  const auto& cars = monitor.cars();
  j += ",\n    \"derailment\": {\"derailed\": " + std::string(e.derailed ? "true" : "false");
  j += ", \"time\": " + (e.derailed ? json_number(e.time) : std::string("null"));
  j += ", \"wheel\": " +
       (e.derailed && e.wheel >= 0 ? json_string(wheels[static_cast<std::size_t>(e.wheel)].label)
                                   : std::string("null"));
  j += ", \"car\": " +
       (e.derailed && e.car >= 0 && e.car < static_cast<int>(cars.size())
            ? json_string(cars[static_cast<std::size_t>(e.car)].label)
            : std::string("null"));
  j += ", \"mode\": " + json_string(to_string(e.mode));
  j += ", \"correlation\": " + (e.derailed ? json_number(e.correlation) : std::string("null"));
  j += "}";
  // Each car's verdict (the first criterion that fired for it) and its roll maxima.
  j += ",\n    \"car_verdicts\": [";
  const auto& events = monitor.car_derailments();
  const auto& car_maxima = monitor.car_maxima();
  for (std::size_t c = 0; c < cars.size(); ++c) {
    const DerailmentEvent& v = events[c];
    j += c == 0 ? "\n      " : ",\n      ";
    j += "{\"car\": " + json_string(cars[c].label) +
         ", \"derailed\": " + std::string(v.derailed ? "true" : "false") +
         ", \"time\": " + (v.derailed ? json_number(v.time) : std::string("null")) +
         ", \"criterion\": " + json_string(to_string(v.criterion)) +
         ", \"mode\": " + json_string(to_string(v.mode)) +
         ", \"mechanism\": " + json_string(to_string(v.mechanism)) +
         ", \"wheel\": " +
         (v.derailed && v.wheel >= 0 ? json_string(wheels[static_cast<std::size_t>(v.wheel)].label)
                                     : std::string("null")) +
         ", \"stability_angle\": " +
         (std::isfinite(cars[c].stability_angle) ? json_number(cars[c].stability_angle) : std::string("null")) +
         ", \"max_body_roll\": " + json_number(car_maxima[c].body_roll) +
         ", \"max_wheelset_roll\": " + json_number(car_maxima[c].wheelset_roll) + "}";
  }
  j += "]}";
  return j;
}

}  // namespace railquake
