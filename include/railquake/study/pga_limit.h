// Sub cases along the line and PGA_L per evaluation unit (studies.md "From one run to a
// line", paper Fig. 5 and 11).
//
// Sub cases: the line is cut into evaluation units of unit_length (25 m, a car) from the
// start of its first structure after the pre-run section (the pre-run and post-run sections
// are not evaluated: they stand for what lies beyond the line); sub case k covers units [k n, k n + n) with an n-car train (n = 8), placed so that
// at the motion's dominance time the cars stand over those units, the first car over the
// unit furthest along the running direction. The last sub case, when fewer than n units
// remain, is moved back to end at the line's end: its cars over units already covered are
// run but not counted (each unit is counted once, by the sub case that owns it). The model
// line's 6 296 m between its pre-run and post-run sections make 251 units in 32 sub cases
// (the paper's line: 248 in about 31).
//
// The dominance time is the motion's (seismic/dominance.h, or the file's override). The
// section that a coupled run models starts its own wave-passage clock (structure/viaduct.h:
// the first-hit block of the section at zero delay), so every sub case sees the motion arrive
// the same way and the dominance time needs no per-section shift.
//
// PGA_L of a unit: the lowest PGA level (on the grid pga_min, pga_min + step, ...,
// <= pga_max) at which the car over it derails (wheel lateral displacement > 70 mm); the same
// for deviation (its wheel passes the guide device). Two searches:
//   stepwise   (the paper's): levels in increasing order, each run watching the units not
//              yet decided, until every unit is decided or pga_max is reached;
//   bracketing: pga_max first (units that stay on the rail there are "none up to pga_max"),
//              then bisection on the grid: each run at the middle of the widest open bracket
//              among the undecided units, updating every unit's bracket from the verdicts
//              of that run; a unit is decided when its bracket is one step wide.
// Both assume that a unit that derails at some PGA derails at every higher one; where a
// run contradicts a bracket (non-monotone response), bracketing keeps the bracket and the
// two searches can then differ (tests/pga_limit_test.cpp compares them). Runs stop early
// once the verdicts of every watched unit are settled (CoupledCase::stop_when_settled): a
// unit is watched for the verdicts whose brackets contain the run's level, so a unit whose
// deviation bracket does not contain it is settled by its derailment alone.
#pragma once

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "railquake/seismic/ground_motion.h"
#include "railquake/structure/line.h"
#include "railquake/study/coupled_run.h"

namespace railquake {

struct SubCase {
  int index = 0;
  int first_unit = 0;   // of the train's first (rearmost along x for heading +1) car
  int owned_units = 0;  // units [first_owned, first_owned + owned_units) are counted here
  int first_owned = 0;
  double x_front_at_dominance = 0.0;
  // car k stands over unit car_unit[k] at the dominance time
  std::vector<int> car_unit;
};

// The evaluated stretch: from the end of a leading pre_run block (else the line's start) to
// the start of a trailing post_run block (else the line's end).
double evaluation_start(const Line& line);
double evaluation_end(const Line& line);
// Centre of evaluation unit `unit` along the line [m].
double unit_centre(const Line& line, int unit, double unit_length);
int num_units(const Line& line, double unit_length);
// std::invalid_argument when the line is shorter than `cars` units or unit_length <= 0.
std::vector<SubCase> plan_sub_cases(const Line& line, double unit_length, int cars, int heading);

enum class PgaSearch { stepwise = 0, bracketing = 1 };
const char* to_string(PgaSearch s);

struct PgaSearchOptions {
  PgaSearch method = PgaSearch::bracketing;
  double pga_min = 0.5;   // m/s^2 (50 gal): the first level
  double pga_max = 15.0;  // m/s^2 (1500 gal)
  double step = 0.5;      // m/s^2 (50 gal)
  bool deviation = true;  // also search the deviation PGA_L
  // false with a message: 0 < pga_min <= pga_max, step > 0, at most 1000 levels.
  bool IsValid(std::string* error) const;
  int num_levels() const;
  double level(int k) const { return pga_min + step * k; }
};

// One coupled run of a search.
struct SearchRun {
  double pga = 0.0;  // m/s^2
  bool ok = true;
  std::string message;  // the solver's reason when not ok
  bool stopped_early = false;
  long steps = 0;
  double wall_seconds = 0.0;
  int derailed = 0, deviated = 0;  // cars
  // "ida" or "newmark"; "newmark" after an IDA failure too (ida_failure says why IDA failed).
  std::string integrator;
  std::string ida_failure;
};

inline constexpr double kNoLimit = std::numeric_limits<double>::infinity();

struct UnitLimit {
  int unit = 0;
  double x_centre = 0.0;
  double pga_derailment = kNoLimit;  // m/s^2; kNoLimit: none up to pga_max
  double pga_deviation = kNoLimit;
  double safe_derailment = 0.0;      // highest level known not to derail (0: none known)
  DerailmentMode mode = DerailmentMode::none;  // at the limit
  double max_surface_force = 0.0;    // at the deviation/derailment limit run [N]
  // A run it needed failed before the car's verdict was known: no limit is claimed. A run
  // that fails after the car has derailed (or deviated) still settles that verdict at its
  // level: both are for good once they happen (the monitor never takes one back).
  bool failed = false;               // no derailment limit (and so no deviation limit)
  bool deviation_failed = false;     // the derailment limit stands, the deviation one is unknown
  // Both flags in one number (the store's units.failed column and the units CSV's failed
  // column): 0 a full result, 1 none, 2 the derailment limit only.
  int failure_code() const { return failed ? 1 : (deviation_failed ? 2 : 0); }
  void set_failure_code(int code) {
    failed = code == 1;
    deviation_failed = code == 2;
  }
};

// One unit's bracket of PGA level indices in the search.
struct PgaBracket {
  int lo = -1;  // highest level index known safe (-1: zero PGA)
  int hi = 0;   // lowest level index known to fail (K: none known up to pga_max)
  bool open() const { return hi - lo > 1; }
  bool contains(int m) const { return lo < m && m < hi; }
};

// What one run at level index m says of one unit (the search's step, public for its test):
// `derailed` / `deviated` are the unit's car's verdicts when the run ended, `complete` that
// it ended normally (or once all it watched was settled). A verdict that happened settles
// the level even in a run that failed later; "did not happen" needs a complete run, else
// u.failed (derailment unknown) or u.deviation_failed is set. Only brackets that contain m
// change. Returns true when the run left something the unit needed at m unknown.
bool settle_unit(PgaBracket& derailment, PgaBracket& deviation, UnitLimit& u, int m, bool complete,
                 bool derailed, bool deviated);

struct SubCaseResult {
  SubCase sub_case;
  std::vector<UnitLimit> units;  // the owned units
  std::vector<SearchRun> runs;
  std::string failure;           // the first failed run's reason ("" if none)
  double wall_seconds = 0.0;
  int dofs = 0;
};

// Runs the search for one sub case. `base` is the processed motion; the run scales it to
// each level (PGV scales with it). A run whose IDA integration fails (the corrector does not
// converge down to the minimum step: a wheel in a non-smooth contact state) is run again,
// once, with Newmark on the same residual (CoupledRunOptions::newmark, fixed step with
// halving), and the run records both. A run that still fails is recorded; what its cars did
// before it stopped counts (derailed, deviated: see settle_unit), what it left unknown makes
// the units that needed it failed (or deviation_failed); "not derailed" is never taken from
// a failed run. `on_run`, when set, is called after each run (progress reports).
SubCaseResult search_pga_limit(const Line& line, const GroundMotion& base, double dominance_time,
                               const SubCase& sub_case, const CoupledRunOptions& run,
                               const PgaSearchOptions& search,
                               const std::function<void(const SearchRun&)>& on_run = {});

}  // namespace railquake
