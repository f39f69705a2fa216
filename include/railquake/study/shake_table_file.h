// The shake-table study file (studies/shake_table.yaml): strict YAML, every error one
// ModelError with file:line:col and the rule. Schema:
//
//   study: shake_table                      # required, says what the file is
//   name?: <string>
//   description?: <string>
//   vehicle: <path>                         # vehicle file, relative to this file
//   speeds_kmh: [0, 270]                    # required, each >= 0
//   frequencies_hz: [..] | {from, to, step} # required, each > 0
//   input?: {cycles: 10, ramp_cycles: 2, settle_time: 1.0}
//   search?: {amplitude_min: 0, amplitude_max: 0.3, resolution: 0.001,   [m]
//             sweep_points: 8}            # integer 2..1000: the sweep before the bisection
//   ida?: {rtol, atol, max_order, max_step, min_step, max_steps, stall_steps, stall_advance,
//          event_location,
//          error_test: all | displacements_only}
//   monitor?: {lateral_limit: 0.070, rise_limit: 0.030, mode_window: 1.0,
//              quotient_min_load: 5600, unloaded_load: 564, overturning_time: 1.0,
//              roll_hysteresis: 0.001, climb_contact_time: 0.05, climb_quotient: 0.8,
//              lift_window: 2.0}          # DerailmentMonitorOptions (derailment_monitor.h)
// The car always carries the post-derailment model with its default parameters.
#pragma once

#include <string>

#include "railquake/study/shake_table.h"

namespace railquake {

ShakeTableStudy load_shake_table_study(const std::string& path);
ShakeTableStudy parse_shake_table_study(const std::string& text, const std::string& file);

}  // namespace railquake
