// The shake-table study (issue 3): one car, standing or running, on track shaken laterally
// by a ramped sinusoid; per frequency, the smallest amplitude at which a wheel's lateral
// displacement relative to its rail exceeds the derailment limit (70 mm), found by
// bisection, with the derailment mode. This is the vehicle's check against full-scale
// shake-table experience: the limit should fall with frequency, with lower-centre rolling at
// low frequency and upper-centre rolling higher up.
//
// Bisection assumes that derailment is monotone in amplitude over [amplitude_min,
// amplitude_max]; a non-derailing amplitude_max is reported as "no derailment up to". A
// solver failure is reported with its reason and ends that frequency's search (never
// counted as either answer).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "railquake/analysis/derailment_monitor.h"
#include "railquake/integrators/ida.h"
#include "railquake/vehicle/car.h"

namespace railquake {

struct ShakeTableStudy {
  std::string name = "shake_table";
  std::string file;                    // where it was read from ("" if built in code)
  std::uint64_t source_hash = 0;
  VehicleParameters vehicle;
  std::string vehicle_file;
  std::vector<double> speeds_kmh{0.0, 270.0};
  std::vector<double> frequencies_hz;  // e.g. 0.5, 0.75, ..., 3.0
  double cycles = 10.0;                // total cycles of the input, ramps included
  double ramp_cycles = 2.0;            // cosine ramp up, and down, in cycles
  double settle_time = 1.0;            // watched after the input stops [s]
  double amplitude_min = 0.0;          // [m], assumed safe
  double amplitude_max = 0.30;         // [m]
  double resolution = 0.001;           // bisection stops when the bracket is this narrow [m]
  IdaOptions ida;                      // t_start/t_end are set per case
  DerailmentMonitorOptions monitor;    // stop_at_derailment forced on
  bool IsValid(std::string* error) const;
};

// One simulated case.
struct ShakeTableRun {
  double amplitude = 0.0;
  bool derailed = false;
  DerailmentEvent event;
  double max_lateral_displacement = 0.0;  // over all wheels [m]
  RunSummary summary;
};

// The answer for one (speed, frequency).
struct ShakeTableLimit {
  double speed_kmh = 0.0, frequency_hz = 0.0;
  enum class Status { found, not_up_to_max, derails_at_min, solver_failure } status = Status::found;
  double limit_amplitude = 0.0;   // smallest derailing amplitude found [m]
  double safe_amplitude = 0.0;    // largest non-derailing amplitude found [m]
  DerailmentMode mode = DerailmentMode::none;  // at limit_amplitude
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

// Runs every (speed, frequency) on `jobs` threads; the result order and numbers do not
// depend on `jobs`. `progress` (optional) is called from the workers under a lock.
std::vector<ShakeTableLimit> run_shake_table(const ShakeTableStudy& study, int jobs,
                                             const std::function<void(const ShakeTableProgress&)>& progress = {});

// One case at a given amplitude (exposed for tests).
ShakeTableRun run_shake_table_case(const ShakeTableStudy& study, double speed_kmh,
                                   double frequency_hz, double amplitude);

// speed_kmh, frequency_hz, status, limit_amplitude_m, safe_amplitude_m,
// limit_acceleration_gal, mode, runs, wall_s
std::string shake_table_csv(const std::vector<ShakeTableLimit>& limits);
std::string shake_table_json(const ShakeTableStudy& study, const std::vector<ShakeTableLimit>& limits);

}  // namespace railquake
