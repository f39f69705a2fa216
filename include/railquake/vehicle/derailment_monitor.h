// Derailment criteria during a run (model.md section 7), as an Observer called after every
// accepted step. The verdict is given per wheel and per car, with its time, wheel, the
// criterion that fired first and the mode.
//
// Criteria (DerailmentCriterion; the first to fire decides, per wheel and per car):
//   - lateral:    |WheelRailState::lateral_displacement| > lateral_limit (70 mm, the
//                 Japanese displacement-limit standard): the contact point relative to its
//                 rail, as the contact computes it. Time: the accepted step where it is seen.
//   - climb_over: the wheel's WheelRailContact::derailed() became true (its derail switch
//                 fired: the flange tip passed over the rail head, or the wheel fell inside,
//                 and it went over to the post-derailment contact). Time: derailed_at(). The
//                 switch fires in accept_step, after this observer saw that step, so it is
//                 seen at the next accepted step, with its own (earlier) time.
//   - overturning (per car; the car's verdict wheel is the one of the lifted side, or of the
//                 car, with the largest rise):
//       (a) |body roll| > the car's static stability angle (MonitoredCar::stability_angle,
//           static_stability_angle(): the combined CG over the contact point of the outer
//           wheels), or
//       (b) one side unloaded: every wheel of that side carries a vertical force <=
//           unloaded_load (on its rail: WheelRailState::vertical_force; once switched: the
//           post-derailment contact's vertical_force), with the roll lifting that side
//           (roll > 0 lifts the left), for overturning_time without interruption, while
//           |roll| grows: the episode restarts whenever |roll| falls more than
//           roll_hysteresis below its largest value in the episode (a rocking car rolls
//           back), and it fires only if |roll| is then above its value at the start.
//     A car that overturns is derailed.
//   - wheel rise > rise_limit (30 mm, the flange height) is recorded (time first exceeded,
//     time above, maximum) but is not a criterion by itself: a rise over the flange height
//     either ends in a climb-over (the switch) or falls back.
//
// Modes. Two fields, both DerailmentMode:
//   mode (kept from the first version): the phase of the car body's lateral displacement y
//     and roll over the mode_window before the verdict: with this code's signs (y to the
//     left, roll lifting the left side) a body rolling about a centre below its CG moves
//     its CG by y = -roll * d (d > 0 the height of the CG above the centre), so
//       sum y * roll < 0  ->  lower_centre_rolling;  >= 0  ->  upper_centre_rolling.
//   mechanism: how the wheel or car came off, the first rule that holds, in this order:
//     1. overturning:  the criterion is overturning.
//     2. rocking:      alternate wheel lift in lower-centre rolling: both sides of the car
//                      had a free lift within lift_window before the verdict, and the phase
//                      mode is lower_centre_rolling (the published picture: rocking below
//                      about 1 Hz; alternate lifts of an upper-centre rolling car at 2 Hz go
//                      on to rules 3-5). A free lift of side S: some wheel of S carries at
//                      most unloaded_load and has no flange contact while every wheel of the
//                      other side carries more, at an accepted step.
//     3. flange_climb: the verdict wheel had sustained flange contact (one unbroken episode
//                      of flange contact lasting >= climb_contact_time) reaching Q/P >=
//                      climb_quotient, which began before the wheel's rise last went above
//                      rise_limit (or before the verdict, if it never did) and lasted until
//                      no earlier than mode_window before it.
//     4. jump_up:      the verdict wheel's rise went above rise_limit with no sustained
//                      flange episode (whatever its Q/P) seen in the mode_window before.
//     5. otherwise the phase mode (lower_ or upper_centre_rolling): e.g. a wheel pressed on
//        its flange for long but at Q/P below climb_quotient before it rose.
//
// Also recorded: per wheel maxima (lateral displacement, rise, Q/P, flange, normal force),
// the minimum vertical force, the time above the flange height (integrated over accepted
// steps by the trapezoid rule on the indicator rise > rise_limit), per car the largest
// |body roll| and |wheelset roll|. It can stop the run at the first verdict
// (TerminationReason::stopped_by_observer).
#pragma once

#include <array>
#include <deque>
#include <limits>
#include <string>
#include <vector>

#include "railquake/contact/post_derailment.h"
#include "railquake/contact/wheel_rail_contact.h"
#include "railquake/integrators/observer.h"
#include "railquake/system/assembler.h"
#include "railquake/vehicle/car.h"

namespace railquake {

// Values are stored as integers and names in study results: append, never renumber, and
// keep the names of the first three.
enum class DerailmentMode {
  none,
  lower_centre_rolling,
  upper_centre_rolling,
  rocking,
  flange_climb,
  jump_up,
  overturning,
};
const char* to_string(DerailmentMode m);

enum class DerailmentCriterion { none, lateral, climb_over, overturning };
const char* to_string(DerailmentCriterion c);

// Height of the car's combined centre of gravity above the rail top on level track:
//   h_G = (m_b Hb + 2 m_t HT + 4 m_w r0) / (m_b + 2 m_t + 4 m_w)
// (body, trucks, wheelsets at their CG heights; suspension deflection neglected).
// 1.1987 m for the default car.
double combined_cg_height(const VehicleParameters& vehicle);
// The static stability angle: a rigid car tipping about the contact point of its outer
// wheels (half-distance b) overturns when its CG passes over that point:
//   phi_c = atan(b / h_G)   (Housner's alpha for a block of half-width b, CG height h_G)
// 0.5561 rad = 31.86 deg for the default car (b = 0.745 m, h_G = 1.1987 m). The suspension
// lets the body roll more than the wheelsets, so the body's roll reaches phi_c a little
// before the car as a whole does: the criterion is on the safe side.
double static_stability_angle(const VehicleParameters& vehicle);

struct MonitoredWheel {
  const WheelRailContact* contact = nullptr;
  // Its post-derailment contact (null without): the wheel's load once it has switched.
  const PostDerailmentContact* post = nullptr;
  int car = 0;          // index into the cars
  std::string label;    // e.g. "car1.ws2.left"
};

// The car's wheels are the MonitoredWheels with this car's index; their side is the
// contact's side().
struct MonitoredCar {
  DofId body_lateral = -1, body_roll = -1;
  std::vector<DofId> wheelset_roll;  // for the maximum wheelset roll; may be empty
  // [rad]; infinity switches criterion (a) of overturning off.
  double stability_angle = std::numeric_limits<double>::infinity();
  std::string label;
};

// Every wheel of a train (car index, post-derailment contact, label = the contact's name)
// and every car (body y and roll, wheelset rolls, the stability angle of `vehicle`), for a
// DerailmentMonitor over the whole train.
std::vector<MonitoredWheel> monitored_wheels(const TrainHandles& train);
std::vector<MonitoredCar> monitored_cars(const TrainHandles& train, const VehicleParameters& vehicle);

struct DerailmentMonitorOptions {
  double lateral_limit = 0.070;  // [m]
  double rise_limit = 0.030;     // [m]
  double mode_window = 1.0;      // [s]
  // Q/P is taken only while the wheel's vertical force exceeds this (10 % of the default
  // static wheel load) [E]: at lift-off and landing P -> 0 and Q/P has no meaning.
  double quotient_min_load = 5.6e3;  // [N]
  // Overturning (b): a wheel carrying at most this is unloaded (1 % of the default static
  // wheel load: below it the Hertz compression is 0.04 mm, numerically a lifted wheel) [E].
  double unloaded_load = 564.0;      // [N]
  // One side unloaded with the roll growing for this long [E]: longer than the lift of a
  // rocking car (a quarter period of 1 Hz shaking, 0.25 s; half of 0.5 Hz shaking).
  double overturning_time = 1.0;     // [s]
  double roll_hysteresis = 1.0e-3;   // [rad] [E]: 0.06 deg, above the solver's noise
  // Mechanism rules [E]: a sustained flange episode, the Q/P of a climbing flange (0.8, the
  // evaluation limit of the Japanese practice, below Nadal's 1.12 for 65 deg and mu 0.3),
  // the window of alternate lifts (two half periods at 1 Hz).
  double climb_contact_time = 0.05;  // [s]
  double climb_quotient = 0.8;
  double lift_window = 2.0;          // [s]
  bool stop_at_derailment = false;
  bool IsValid(std::string* error) const;
};

// One verdict (a wheel's or a car's).
struct DerailmentEvent {
  bool derailed = false;
  double time = 0.0;
  int wheel = -1, car = -1;
  DerailmentCriterion criterion = DerailmentCriterion::none;
  DerailmentMode mode = DerailmentMode::none;       // lower/upper-centre rolling (phase)
  DerailmentMode mechanism = DerailmentMode::none;  // rocking, flange_climb, ... (see above)
  double correlation = 0.0;  // normalised sum y * roll over the window, in [-1, 1]
};

struct WheelMaxima {
  double lateral_displacement = 0.0;  // max |y - y_R|
  double rise = -std::numeric_limits<double>::infinity();
  double derailment_quotient = 0.0;   // max Q/P
  double flange_force = 0.0, normal_force = 0.0;
  double min_vertical_force = std::numeric_limits<double>::infinity();  // [N]
  double time_above_rise_limit = 0.0; // [s]
  double rise_exceeded_at = -1.0;     // time rise > rise_limit first, -1 never
  double derailed_at = -1.0;          // time |lateral| > lateral_limit first, -1 never
  double climbed_over_at = -1.0;      // the contact's derailed_at(), -1 never
  DerailmentEvent verdict;            // this wheel's first criterion (lateral, climb_over)
};

struct CarMaxima {
  double body_roll = 0.0;      // max |roll| of the body [rad]
  double wheelset_roll = 0.0;  // max |roll| over the car's wheelsets [rad]
};

class DerailmentMonitor final : public Observer {
 public:
  DerailmentMonitor(Assembler& assembler, std::vector<MonitoredWheel> wheels,
                    std::vector<MonitoredCar> cars, DerailmentMonitorOptions options = {});
  bool on_output(double t, std::span<const double> y, std::span<const double> yp) override;
  bool on_step(double t, std::span<const double> y) override;

  const std::vector<WheelMaxima>& wheel_maxima() const { return maxima_; }
  const std::vector<CarMaxima>& car_maxima() const { return car_maxima_; }
  const std::vector<MonitoredWheel>& wheels() const { return wheels_; }
  const std::vector<MonitoredCar>& cars() const { return cars_; }
  // The first verdict of the train (derailed false if none).
  const DerailmentEvent& first_derailment() const { return event_; }
  // Each car's first verdict (derailed false for a car that did not), with its mode.
  const std::vector<DerailmentEvent>& car_derailments() const { return car_events_; }
  // Latest state of each wheel (from the last accepted step).
  const std::vector<WheelRailState>& last_states() const { return last_; }
  std::string report() const;

  // The same checks on given wheel states and body/wheelset rolls, for tests that feed the
  // monitor synthetic states (the cars' DOF ids are not read): `states` one per wheel,
  // `loads` the vertical force of each wheel, `body` {y, roll} per car, `wheelset_roll` the
  // largest |roll| of each car's wheelsets. climb-over is read from the contacts.
  bool check_states(double t, const std::vector<WheelRailState>& states,
                    const std::vector<double>& loads,
                    const std::vector<std::array<double, 2>>& body,
                    const std::vector<double>& wheelset_roll);

 private:
  bool check(double t, std::span<const double> y);
  void record_verdict(DerailmentEvent& e, double t, int wheel, int car, DerailmentCriterion c);
  DerailmentMode mechanism(double t, int wheel, int car, DerailmentCriterion c, DerailmentMode phase) const;

  Assembler& a_;
  std::vector<MonitoredWheel> wheels_;
  std::vector<MonitoredCar> cars_;
  DerailmentMonitorOptions o_;
  std::vector<WheelMaxima> maxima_;
  std::vector<CarMaxima> car_maxima_;
  std::vector<WheelRailState> last_;
  DerailmentEvent event_;
  std::vector<double> zeros_;
  struct Sample { double t, y, roll; };
  std::vector<std::deque<Sample>> history_;  // per car, over the mode window
  std::vector<DerailmentEvent> car_events_;
  // Per-wheel bookkeeping for the mechanism rules.
  struct WheelTrack {
    bool above = false;               // rise > rise_limit at the previous step
    double rise_start = -1.0;         // when the rise last went above rise_limit
    double flange_start = -1.0;       // start of the current flange episode, -1 none
    double flange_quotient = 0.0;     // max Q/P in it
    double climb_flange_start = -1.0; // start of the last qualifying (sustained, high Q/P) episode
    double climb_flange_seen = -1.0;  // last time it was seen qualifying
    double sustained_flange_seen = -1.0;  // last time any sustained episode was seen
  };
  std::vector<WheelTrack> track_;
  struct CarTrack {
    std::array<double, 2> free_lift{-1.0, -1.0};   // last free lift of the left [0], right [1]
    std::array<double, 2> unloaded_since{-1.0, -1.0};
    std::array<double, 2> roll_start{0.0, 0.0}, roll_peak{0.0, 0.0};
  };
  std::vector<CarTrack> car_track_;
  std::vector<std::vector<int>> car_wheels_;  // wheel indices of each car
  std::vector<double> loads_;                     // scratch of check()
  std::vector<std::array<double, 2>> body_;
  std::vector<double> wheelset_roll_;
  double prev_t_ = -1.0;
  bool any_step_ = false;
};

}  // namespace railquake
