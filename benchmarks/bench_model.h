// The shipped model line and the synthesised L2 spectrum II wave that the structure, coupled
// and integrator benchmarks share (each loaded or synthesised once per program).
#pragma once

#include <string>

#include "railquake/io/line_file.h"
#include "railquake/io/synthesis_file.h"
#include "railquake/seismic/motion_processing.h"
#include "railquake/seismic/dominance.h"
#include "railquake/structure/line.h"
#include "railquake/study/coupled_run.h"
#include "railquake/study/pga_limit.h"

namespace railquake::bench {

// models/line_6300.csv.
inline const Line& model_line() {
  static const Line l = load_line(std::string(RAILQUAKE_SOURCE_DIR) + "/models/line_6300.csv");
  return l;
}

// models/motions/l2_spectrum_II_g2.yaml synthesised with seed 1 and baseline-corrected
// (2.6 s of CPU: outside every timed region); scale it with scale_to_pga.
inline const GroundMotion& spectrum_ii_wave() {
  static const GroundMotion g = [] {
    SynthesisFile f = load_synthesis_file(std::string(RAILQUAKE_SOURCE_DIR) + "/models/motions/l2_spectrum_II_g2.yaml");
    f.options.seed = 1;
    return baseline_correct(synthesise(f.target, f.options).motion);
  }();
  return g;
}

// The coupled case of sub case 11 of the model line (units 88-95, the fragility study's plan:
// 25 m units, 8 cars) under `g` (which must outlive the case), timed by g's dominance time.
inline CoupledCase sub_case_11(const GroundMotion& g) {
  const std::vector<SubCase> plan = plan_sub_cases(model_line(), 25.0, 8, 1);
  CoupledCase c;
  c.line = &model_line();
  c.ground = &g;
  c.dominance_time = dominance_time(g).time;
  c.x_front_at_dominance = plan.at(11).x_front_at_dominance;
  return c;
}

}  // namespace railquake::bench
