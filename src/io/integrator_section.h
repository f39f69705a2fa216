// Internal to io: the one reader of the `ida:` and `newmark:` sections, used by every file
// kind that has them (model files under `integrator:`, shake-table and line-response studies
// at the top, fragility studies under `run:`). One schema (models/README.md "Integrator
// options"): every key optional, a key not written keeps the value the caller set (each
// file kind has its own defaults, e.g. a shake-table study's max_steps 400000).
//   ida:     rtol > 0, atol > 0, max_order 1..5, max_step >= 0, initial_step >= 0,
//            min_step >= 0, max_steps >= 1, stall_steps >= 0, stall_advance >= 0 (both or
//            neither non-zero: IsValid), event_location, restart_at_events (booleans),
//            error_test all | displacements_only, linear_solver klu | dense
//   newmark: step > 0, beta, gamma (both or neither), hht_alpha, force_tolerance > 0,
//            displacement_tolerance >= 0, max_iterations >= 1, modified_newton (boolean),
//            max_halvings >= 0, linear_solver klu | dense
// The cross-field rules (HHT range, step against the output interval, min_step against
// max_step) are the options' own IsValid, checked by the caller once t_end is known.
#pragma once

#include <string>
#include <vector>

#include "railquake/integrators/ida.h"
#include "railquake/integrators/newmark.h"
#include "yaml_schema.h"

namespace railquake::io_detail {

const std::vector<std::string>& ida_section_keys();
const std::vector<std::string>& newmark_section_keys();

// Reads parent's `ida:` / `newmark:` section, when it has one, into `o`; the keys written and
// their locations are appended to `written` (for locate_option). true when the section is there.
bool read_ida_section(const MapReader& parent, IdaOptions& o, KeyLocations* written = nullptr);
bool read_newmark_section(const MapReader& parent, NewmarkOptions& o, KeyLocations* written = nullptr);

}  // namespace railquake::io_detail
