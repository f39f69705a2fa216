// Derailment criteria during a run (model.md section 7), as an Observer called after every
// accepted step:
//   - derailment: |wheel lateral displacement relative to its rail| > lateral_limit (70 mm,
//     the Japanese displacement-limit standard); the first time, wheel and car are kept;
//   - wheel rise > rise_limit (30 mm, the flange height) is recorded too;
//   - the derailment mode from the phase of the car body's lateral displacement y and roll
//     over the mode_window before derailment: with this code's signs (y to the left, roll
//     lifting the left side) a body rolling about a centre below its CG moves its CG by
//     y = -roll * d (d > 0 the height of the CG above the centre), so
//       sum y * roll < 0  ->  lower-centre rolling;  > 0  ->  upper-centre rolling.
//   - per wheel maxima: lateral displacement, rise, Q/P, flange force, normal force.
// It can stop the run at derailment (TerminationReason::stopped_by_observer).
#pragma once

#include <deque>
#include <limits>
#include <string>
#include <vector>

#include "railquake/contact/wheel_rail_contact.h"
#include "railquake/integrators/observer.h"
#include "railquake/system/assembler.h"
#include "railquake/vehicle/car.h"

namespace railquake {

enum class DerailmentMode { none, lower_centre_rolling, upper_centre_rolling };
const char* to_string(DerailmentMode m);

struct MonitoredWheel {
  const WheelRailContact* contact = nullptr;
  int car = 0;          // index into the cars
  std::string label;    // e.g. "car1.ws2.left"
};

struct MonitoredCar {
  DofId body_lateral = -1, body_roll = -1;
  std::string label;
};

// Every wheel of a train (car index, label = the contact's name) and every car (body y and
// roll), for a DerailmentMonitor over the whole train.
std::vector<MonitoredWheel> monitored_wheels(const TrainHandles& train);
std::vector<MonitoredCar> monitored_cars(const TrainHandles& train);

struct DerailmentMonitorOptions {
  double lateral_limit = 0.070;  // [m]
  double rise_limit = 0.030;     // [m]
  double mode_window = 1.0;      // [s]
  // Q/P is taken only while the wheel's vertical force exceeds this (10 % of the default
  // static wheel load) [E]: at lift-off and landing P -> 0 and Q/P has no meaning.
  double quotient_min_load = 5.6e3;  // [N]
  bool stop_at_derailment = false;
  bool IsValid(std::string* error) const;
};

struct WheelMaxima {
  double lateral_displacement = 0.0;  // max |y - y_R|
  double rise = -std::numeric_limits<double>::infinity();
  double derailment_quotient = 0.0;   // max Q/P
  double flange_force = 0.0, normal_force = 0.0;
  double rise_exceeded_at = -1.0;     // time rise > rise_limit first, -1 never
  double derailed_at = -1.0;          // time |lateral| > lateral_limit first, -1 never
};

struct DerailmentEvent {
  bool derailed = false;
  double time = 0.0;
  int wheel = -1, car = -1;
  DerailmentMode mode = DerailmentMode::none;
  double correlation = 0.0;  // normalised sum y * roll over the window, in [-1, 1]
};

class DerailmentMonitor final : public Observer {
 public:
  DerailmentMonitor(Assembler& assembler, std::vector<MonitoredWheel> wheels,
                    std::vector<MonitoredCar> cars, DerailmentMonitorOptions options = {});
  bool on_output(double t, std::span<const double> y, std::span<const double> yp) override;
  bool on_step(double t, std::span<const double> y) override;

  const std::vector<WheelMaxima>& wheel_maxima() const { return maxima_; }
  const std::vector<MonitoredWheel>& wheels() const { return wheels_; }
  const DerailmentEvent& first_derailment() const { return event_; }
  // Each car's first derailment (derailed false for a car that did not), with its mode.
  const std::vector<DerailmentEvent>& car_derailments() const { return car_events_; }
  // Latest state of each wheel (from the last accepted step).
  const std::vector<WheelRailState>& last_states() const { return last_; }
  std::string report() const;

 private:
  bool check(double t, std::span<const double> y);

  Assembler& a_;
  std::vector<MonitoredWheel> wheels_;
  std::vector<MonitoredCar> cars_;
  DerailmentMonitorOptions o_;
  std::vector<WheelMaxima> maxima_;
  std::vector<WheelRailState> last_;
  DerailmentEvent event_;
  std::vector<double> zeros_;
  struct Sample { double t, y, roll; };
  std::vector<std::deque<Sample>> history_;  // per car, over the mode window
  std::vector<DerailmentEvent> car_events_;
};

}  // namespace railquake
