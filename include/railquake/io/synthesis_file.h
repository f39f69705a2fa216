// Synthesis target files (YAML): a target spectrum as a table, the record's length and
// step, its envelope, and optionally the matching, baseline and spectrum settings. Strict
// schema (unknown keys rejected); every error is one ModelError "file:line:col: ... [rule]".
// Shipped: models/motions/l2_spectrum_{I,II}_g2.yaml. Reference: models/README.md.
//
//   name: <string>
//   description: <string>?
//   standard_pga_gal: <number>?       # the standard wave's own peak, reported beside ours
//   target: {damping: 0.05?, unit: g|gal|m/s2, periods: [s...], sa: [...]}
//   record: {duration: <s>, dt: <s>}
//   envelope: {t0: <s>, tb: <s>, tc: <s>, decay: <1/s>}
//   matching: {band: [min, max]?, tolerance?, match_tolerance?, control_points?,
//              control_range: [min, max]?, fourier_iterations?,
//              max_iterations?, peak_factor?}?
//   baseline: {degree?: 3..10, remove_mean?: bool}?
//   spectrum: {points_per_period?, free_vibration_periods?}?
#pragma once

#include <optional>
#include <string>

#include "railquake/io/model_file.h"  // ModelError
#include "railquake/seismic/synthesis.h"

namespace railquake {

struct SynthesisFile {
  std::string file;
  std::string name, description;
  std::optional<double> standard_pga;  // m/s^2
  TargetSpectrum target;
  SynthesisOptions options;  // seed: set by the caller
  std::uint64_t source_hash = 0;
};

SynthesisFile load_synthesis_file(const std::string& path);
SynthesisFile parse_synthesis_file(const std::string& text, const std::string& file);

}  // namespace railquake
