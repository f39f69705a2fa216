// A ground motion as a model (and, later, a study) file names it: a record or a synthesis
// target, how it is processed, which quantity drives the model, its delay (wave passage),
// and the dominance time (computed, or overridden by the file). As a time function:
//
//   ground: {motion: {record: <path>, format?: auto|at2|knet|two-column, units?: g|gal|m/s2,
//                     pga_gal?: <number>, baseline?: true|false, baseline_degree?: 3..10,
//                     band_pass_hz?: [low, high], quantity?: acceleration|velocity|displacement,
//                     delay?: <s>, dominance_time?: <s>,
//                     dominance?: {band_hz?: [low, high], window?: <s>}}}
//   ground: {motion: {synthesis: <target.yaml>, seed: <integer>, ...the same processing}}
//
// Paths are relative to the file that names them. Processing order: scale to pga_gal (the
// record as read), baseline correction (default on, degree 6), band-pass. `quantity`
// defaults to displacement (a support moved by the ground: its rate is the velocity).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "railquake/io/record_reader.h"
#include "railquake/seismic/dominance.h"
#include "railquake/seismic/ground_motion.h"
#include "railquake/seismic/motion_processing.h"

namespace railquake {

class TimeFunction;

struct MotionSpec {
  std::string record;             // resolved path; or
  std::string synthesis;          // resolved target file path, with
  std::uint64_t seed = 0;
  RecordReadOptions read;
  std::optional<double> pga;      // m/s^2
  bool baseline = true;
  BaselineOptions baseline_options;
  std::optional<BandPassOptions> band_pass;
  MotionQuantity quantity = MotionQuantity::displacement;
  double delay = 0.0;             // s
  std::optional<double> dominance_time;  // s, overrides the computed one
  DominanceOptions dominance;
};

// The processed motion (reads or synthesises it). ModelError for a bad record or target
// (located in that file); std::invalid_argument for processing that cannot be done.
GroundMotion load_motion(const MotionSpec& spec);

// The time function of spec.quantity, delayed by spec.delay.
std::shared_ptr<const TimeFunction> motion_time_function(const MotionSpec& spec,
                                                         const GroundMotion& motion);

// spec.dominance_time when given, else dominance_time(motion, spec.dominance).time.
double dominance_time_of(const MotionSpec& spec, const GroundMotion& motion);

}  // namespace railquake
