// The shake-table study (issue 3, issue 15): one car, standing or running, on track shaken
// laterally by a ramped sinusoid; per frequency, the smallest amplitude at which the car is
// derailed, with the criterion and the mode. The car carries the post-derailment model
// (TrainRails::post_derailment, default PostDerailmentParameters, prescribed rails, no
// deck) and the same DerailmentMonitor verdict as the coupled runs: lateral displacement of
// a wheel's contact point > 70 mm, a climb-over (the wheel's derail switch fired), or the
// car overturning (derailment_monitor.h). The run stops at the first verdict.
//
// The search (search_shake_table_limit) cannot be fooled by a single run:
//   1. a sweep of sweep_points amplitudes evenly spaced over [amplitude_min, amplitude_max]
//      (ends included; an amplitude of 0 is not run: no input, assumed safe);
//   2. the first (lowest) derailing sweep amplitude a_k: bisection in [a_{k-1}, a_k] (the
//      last safe sweep amplitude below it) until the bracket is narrower than resolution;
//   3. a safe sweep amplitude above a_k makes the case non_monotonic (flagged, with the list
//      of those amplitudes); the limit is still the lowest bracket's.
// Status: found; not_up_to_max (no sweep amplitude derails); derails_at_min (a_0 =
// amplitude_min > 0 derails); solver_failure (a run at or below the first derailing sweep
// amplitude, or in the bisection, failed: its reason is kept and the case is never counted
// as either answer; a failure above it only goes into the message).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "railquake/vehicle/derailment_monitor.h"
#include "railquake/integrators/ida.h"
#include "railquake/vehicle/car.h"

namespace railquake {

struct ShakeTableStudy {
  std::string name = "shake_table";
  std::string file;                    // where it was read from ("" if built in code)
  std::uint64_t source_hash = 0;
  VehicleParameters vehicle;
  std::string vehicle_file;
  std::uint64_t vehicle_hash = 0;      // FNV-1a 64 of the vehicle file's bytes (0 if built in code)
  std::vector<double> speeds_kmh{0.0, 270.0};
  std::vector<double> frequencies_hz;  // e.g. 0.5, 0.75, ..., 3.0
  double cycles = 10.0;                // total cycles of the input, ramps included
  double ramp_cycles = 2.0;            // cosine ramp up, and down, in cycles
  double settle_time = 1.0;            // watched after the input stops [s]
  double amplitude_min = 0.0;          // [m], assumed safe
  double amplitude_max = 0.30;         // [m]
  double resolution = 0.001;           // bisection stops when the bracket is this narrow [m]
  int sweep_points = 8;                // >= 2, amplitudes of the sweep, ends included
  PostDerailmentParameters post;       // the post-derailment contact of the switched wheels
  IdaOptions ida;                      // t_start/t_end are set per case
  DerailmentMonitorOptions monitor;    // stop_at_derailment forced on
  bool IsValid(std::string* error) const;
};

// One simulated case (maxima over all wheels, or the car, over the accepted steps until the
// end or the stop at the verdict).
struct ShakeTableRun {
  double amplitude = 0.0;
  bool derailed = false;
  DerailmentEvent event;                  // criterion, mode, mechanism, time, wheel
  std::string wheel;                      // the verdict wheel's label ("" none)
  double max_lateral_displacement = 0.0;  // [m]
  double max_rise = 0.0;                  // [m] (negative: no wheel ever lifted)
  double time_above_flange = 0.0;         // the longest of the wheels' times with rise > rise_limit [s]
  double rise_exceeded_at = -1.0;         // first time a wheel's rise > rise_limit, -1 never
  double min_wheel_load = 0.0;            // smallest vertical force of any wheel [N]
  double max_body_roll = 0.0;             // max |roll| of the car body [rad]
  double max_wheelset_roll = 0.0;         // max |roll| of any wheelset [rad]
  RunSummary summary;
};

// The answer for one (speed, frequency).
struct ShakeTableLimit {
  double speed_kmh = 0.0, frequency_hz = 0.0;
  enum class Status { found, not_up_to_max, derails_at_min, solver_failure } status = Status::found;
  double limit_amplitude = 0.0;   // smallest derailing amplitude found [m]
  double safe_amplitude = 0.0;    // largest non-derailing amplitude found [m]
  DerailmentMode mode = DerailmentMode::none;  // at limit_amplitude (phase: lower/upper)
  DerailmentMode mechanism = DerailmentMode::none;        // at limit_amplitude
  DerailmentCriterion criterion = DerailmentCriterion::none;  // at limit_amplitude
  // A safe sweep amplitude above the first derailing one (the list: those amplitudes [m]).
  bool non_monotonic = false;
  std::vector<double> non_monotonic_amplitudes;
  std::string message;            // the solver's reason on failure
  std::vector<ShakeTableRun> runs;
  double wall_seconds = 0.0;
  // Peak table acceleration of the limit amplitude: A (2 pi f)^2 [m/s^2].
  double limit_acceleration() const;
};
const char* to_string(ShakeTableLimit::Status s);

struct ShakeTableProgress {
  int done = 0, total = 0, failures = 0;
};

// Runs every (speed, frequency) on `jobs` threads, through the study engine with a store in
// memory (shake_table_kind.cpp); the result order and numbers do not depend on `jobs`.
// `progress` (optional) is called after each case, under the engine's lock.
std::vector<ShakeTableLimit> run_shake_table(const ShakeTableStudy& study, int jobs,
                                             const std::function<void(const ShakeTableProgress&)>& progress = {});

// One case at a given amplitude (exposed for tests).
ShakeTableRun run_shake_table_case(const ShakeTableStudy& study, double speed_kmh,
                                   double frequency_hz, double amplitude);

// The sweep amplitudes: sweep_points evenly spaced over [amplitude_min, amplitude_max].
std::vector<double> shake_table_sweep(const ShakeTableStudy& study);

// The search of one (speed, frequency) (see above) with `run` giving the case at an
// amplitude (run_shake_table_case in the study; a fake in tests). Reads the search fields of
// the study only (amplitudes, resolution, sweep_points).
using ShakeTableRunner = std::function<ShakeTableRun(double amplitude)>;
ShakeTableLimit search_shake_table_limit(const ShakeTableStudy& study, double speed_kmh,
                                         double frequency_hz, const ShakeTableRunner& run);

// One row per (speed, frequency): speed_kmh, frequency_hz, status, limit_amplitude_m,
// safe_amplitude_m, limit_acceleration_gal, mode, runs, wall_s, criterion, mechanism,
// non_monotonic (0/1), non_monotonic_amplitudes_m (';'-separated, "" none).
std::string shake_table_csv(const std::vector<ShakeTableLimit>& limits);
// One row per run: speed_kmh, frequency_hz, amplitude_m, ok, derailed, criterion, mode,
// mechanism, time_s, wheel, max_lateral_m, max_rise_m, time_above_flange_s, min_wheel_load_n,
// max_body_roll_rad, max_wheelset_roll_rad, reason (time and wheel "" without a verdict).
std::string shake_table_runs_csv(const std::vector<ShakeTableLimit>& limits);
std::string shake_table_json(const ShakeTableStudy& study, const std::vector<ShakeTableLimit>& limits);

}  // namespace railquake
