// The fragility study (studies.md "Fragility", paper Fig. 11 and 12): for each motion, every
// sub case of the line searched for the PGA_L of its evaluation units (study/pga_limit.h),
// the units composed along the line, and the damage probability at each PGA level (the
// share of units whose PGA_L is at or below it) fitted with lognormal curves (Ceres:
// maximum likelihood and least squares, analysis/fragility.h) for derailment and for
// deviation, with a joint non-crossing fit, confidence intervals from the curvature and from
// a bootstrap over evaluation units (units redrawn with replacement, counts recomposed,
// refitted by maximum likelihood; 2.5/97.5 percentiles), the PGV axis (PGV of the scaled
// motion: the same scaling) and the expected number of damaged cars (probability x expected
// running cars, parameters.md "Operation").
//
// Counting: at level x_j, n_j = the units with a result (failed units are left out and
// reported), z_j = those with PGA_L <= x_j. Units that do not fail up to pga_max count as
// survivors at every level.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "railquake/analysis/fragility.h"
#include "railquake/io/motion_spec.h"
#include "railquake/study/pga_limit.h"

namespace railquake {

struct FragilityMotion {
  std::string name;
  MotionSpec spec;
  // What the motion's results depend on, as text (its YAML and a hash of the record or
  // target file's bytes): part of each case's input hash (study/fragility_store.h).
  std::string input_text;
};

// A variant of the study's model (studies.md: direction, phase difference, guide height,
// track surface, integrator and its options): the base model with some sections replaced.
// Every (variant, motion, sub case) is one case of the study.
struct StudyVariant {
  std::string name;       // "" for the base model of a file without variants
  CoupledRunOptions run;
  std::string input_text;  // its YAML (what it overrides)
};

// One run of the study written with its time series (studies.md "time series", paper
// Fig. 8): the files go beside the store (OUT/series/).
struct SeriesOutput {
  std::string variant;  // "" = the base model (or the only one)
  std::string motion;
  int sub_case = 0;
  double pga = 0.0;     // m/s^2; 0 = the motion as loaded
  int car = 1;          // whose series (1 = front)
  std::string stem() const;  // "<variant>_<motion>_sc<k>_<pga gal>gal_car<c>" (no variant: no prefix)
};

struct FragilityStudy {
  std::string name = "fragility";
  std::string file;
  std::uint64_t source_hash = 0;
  std::string line_file;
  Line line;
  std::vector<FragilityMotion> motions;
  CoupledRunOptions run;               // the base model
  std::vector<StudyVariant> variants;  // empty: the base model alone, named ""
  PgaSearchOptions search;
  std::vector<int> sub_cases;  // empty: all
  int bootstrap_samples = 200;
  std::uint64_t seed = 1;
  double expected_running_cars = 3.674;  // parameters.md "Operation" [P]
  bool figures = true;                   // outputs: figures
  std::vector<SeriesOutput> series;      // outputs: series
  // What every case depends on besides its variant and motion, as text: the YAML of the
  // line, train, structure, wave, rails, post_derailment, run and search sections and a hash
  // of the line and vehicle files' bytes (a change to any of them changes every case's hash).
  std::string input_text;
  // The variants that are run: `variants`, or the base model alone.
  std::vector<StudyVariant> effective_variants() const;
  bool IsValid(std::string* error) const;
};

struct FragilityCurve {
  std::string state;  // "derailment" or "deviation"
  FragilityCounts counts;
  std::vector<double> pgv;  // m/s at each level
  bool fitted = false;      // false when the counts have no failures or no survivors
  std::string message;      // why not fitted
  LognormalFit mle, lsq;    // PGA axis (m/s^2); mle's *_boot_* from the unit bootstrap
  LognormalFit joint;       // the non-crossing joint fit (common beta)
  double median_pgv = 0.0;  // mle.theta in PGV (m/s)
};

struct FragilityMotionResult {
  std::string variant;  // "" for the base model
  std::string name;     // the motion
  double pga = 0.0, pgv = 0.0;    // of the base motion (m/s^2, m/s)
  double dominance_time = 0.0;    // s
  std::vector<SubCaseResult> sub_cases;
  std::vector<UnitLimit> units;   // along the line
  FragilityCurve derailment, deviation;
  int failed_units = 0;            // units without a result
  int deviation_failed_units = 0;  // units with a derailment limit but no deviation one
  double wall_seconds = 0.0;      // sum over its sub cases (CPU-ish when run in parallel)
};


// Composes units, counts and fits of one motion from its sub-case results (exposed for
// tests: a fit from known limits).
void compose_fragility(const FragilityStudy& study, FragilityMotionResult& r);
FragilityCounts count_limits(const std::vector<UnitLimit>& units, const std::vector<double>& levels,
                             bool deviation);

// Strict YAML, paths relative to the file (models/README.md conventions):
//   study: fragility
//   name: <string>?
//   line: <line CSV>
//   motions: [{name: <string>, synthesis: ... | record: ..., seed: ..., ...}]   (motion_spec.h)
//   train: {cars?: 8, speed_kmh?: 270, direction?: forward|reverse, vehicle?: <vehicle YAML>}
//   structure: {law?, yaw?, unloading_exponent?, ultimate_ductility?, deck_width?}
//   wave: {vs?, incidence_deg?, direction?: with_train|against_train|none}
//   rails: {model?: deck|beam, transition_m?: 3.4, window_margin_m?: 0, window_block_m?: 10}
//          (window_*: rail beams only in a window that moves with the train, margin_m beyond
//          the end wheels, stepping by block_m; 0 = over the whole section; model: beam only)
//          error_test?: false (the rail beams' DOFs in IDA's local error test, model: beam
//          only; CoupledRunOptions::rail_error_test)
//   post_derailment: {enabled?: true, guide?: external|internal|none, guide_height_mm?: 235,
//                     surface?: flat|sleepers, surface_stiffness_kn_mm?: 150}
//   run: {lead_s?: 3, tail_s?: 3, integrator?: ida|newmark, rtol?, atol?, newmark_step_s?,
//         section_margin_m?: 30, max_steps?: 150000, fallback?: newmark|none}
//   search: {method?: bracketing|stepwise, pga_min_gal?: 50, pga_max_gal?: 1500, step_gal?: 50,
//            deviation?: true}
//   sub_cases: [<index>, ...]?
//   variants: [{name: <string>, train?: {...}, structure?: {...}, wave?: {...}, rails?: {...},
//               post_derailment?: {...}, run?: {...}}]?   (each section as above, applied on
//               top of the base model: only the keys it names change; names unique, [A-Za-z0-9_-])
//   fit: {bootstrap?: 200, seed?: 1, expected_running_cars?: 3.674}
//   outputs: {figures?: true, series?: [{variant?: <name>, motion: <name>, sub_case: <k>,
//             pga_gal?: <as loaded>, car?: 1}]}
FragilityStudy load_fragility_study(const std::string& path);
FragilityStudy parse_fragility_study(const std::string& text, const std::string& file);

// Outputs: units along the line (PGA_L), the counts per level, every run, and a JSON
// summary with the fits.
std::string fragility_units_csv(const std::vector<FragilityMotionResult>& results);
std::string fragility_counts_csv(const std::vector<FragilityMotionResult>& results);
std::string fragility_runs_csv(const std::vector<FragilityMotionResult>& results);
std::string fragility_json(const FragilityStudy& study, const std::vector<FragilityMotionResult>& results,
                           double wall_seconds, int jobs);

}  // namespace railquake
