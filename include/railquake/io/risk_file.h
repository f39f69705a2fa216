// The files of a seismic risk study (analysis/risk.h is their mathematics): the hazard
// table, a fragility study's per-unit limits, and the risk file that names them.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "railquake/analysis/risk.h"

namespace railquake {

// ---- Files ------------------------------------------------------------------------------

// "pga_gal,annual_frequency" CSV (that header exactly; gal = cm/s^2, converted to m/s^2; '#'
// comments and blank lines skipped); ModelError (file:line:col [rule]) with the rules of
// parse_fragility_counts: header, format (field count, fewer than 2 rows), number, range
// (pga <= 0 or not strictly increasing, frequency <= 0 or not strictly decreasing);
// file-not-readable from load.
HazardCurve parse_hazard_curve(const std::string& text, const std::string& file);
HazardCurve load_hazard_curve(const std::string& path);

// A row of a fragility study's units CSV (fragility_study.h): header
// "motion,unit,x_centre_m,pga_l_derailment_gal,pga_l_deviation_gal,safe_derailment_gal,mode,
// max_surface_force_kn,failed", optionally with "variant" as the first column; an empty limit
// is infinity. Rules: header, format, number, range (unit < 0, limit <= 0, deviation below
// derailment, failed not 0, 1 or 2), empty (no motion name). failed 2 (a derailment limit
// without a deviation limit) is left out as 1 is: the event tree needs both.
struct UnitLimitRow {
  std::string variant;  // "" without the column
  std::string motion;
  RiskUnit limits;      // m/s^2
  bool failed = false;  // the unit has no full result (its limits are not read)
};
std::vector<UnitLimitRow> parse_unit_limits(const std::string& text, const std::string& file);
std::vector<UnitLimitRow> load_unit_limits(const std::string& path);

// The curves of one (variant, motion).
struct RiskCurves {
  std::string variant;  // "" when none
  std::string motion;
  std::string fit;      // "joint" (non-crossing, both states), "mle", or "given" (inline)
  bool derailment_fitted = true;
  LognormalFragility derailment;
  std::optional<LognormalFragility> deviation;  // unset: not fitted / not given
  std::string message;  // why a curve is missing (the study's message)
};

// The risk file (strict YAML, unknown keys refused, paths relative to the file):
//   risk: line                       # the only kind
//   description?: <string>
//   hazard: <pga_gal,annual_frequency CSV>
//   fragility: <a fragility study's JSON>  | curves: [{name, variant?, derailment:
//       {median_gal, zeta}, deviation?: {median_gal, zeta}}]     (exactly one of the two)
//   expected_running_cars?: 3.674, existing_probability?: 0.0148
//   units?: <a fragility study's units CSV>   (per-unit risk)
//   costs?: {safe?: 0, derailment?: 0, deviation?: 0}   (per damaged car)
//   extrapolate?: true
// The fragility JSON: "motions": [{"name", "variant"?, "derailment": {"fitted", "message"?,
// "mle_gal": {"median", "zeta"}, "joint_gal"?: {...}}, "deviation": {...}}], a top-level
// "variant" for every motion that has none (missing: ""). The joint (non-crossing) fits when
// both states have one, else the maximum-likelihood fits. A state not fitted is kept as such
// (derailment_fitted false, or deviation unset, with the study's message): the command says
// so, naming the motion. Errors in the JSON or the CSVs are located in those files; a
// deviation median below the derailment median is an error (rule "order").
struct RiskStudy {
  std::string file;
  std::string description;
  std::string hazard_file;
  HazardCurve hazard;
  std::string fragility_file;  // "" when the curves are given inline
  std::vector<RiskCurves> curves;
  std::string units_file;      // "" when none
  std::vector<UnitLimitRow> units;
  RiskOptions options;
};
RiskStudy parse_risk_study(const std::string& text, const std::string& file);
RiskStudy load_risk_study(const std::string& path);

}  // namespace railquake
