// One coupled run of the method (studies.md "a run", paper Fig. 5): an N-car train running
// over a section of the viaduct line during an earthquake, everything in one assembled
// residual (structure blocks on their supports, the rails, the train, its wheel/rail
// contacts and, after a wheel derails, its post-derailment contacts), integrated by IDA+KLU
// or by Newmark on the same residual.
//
// Time line. The train is placed so that at the motion's dominance time t_d its cars cover
// the evaluation units of the sub case: the first car's centre is at x_front_at_dominance
// then, the others follow at the car length. The coupled run covers
// [t_d - lead_time, t_d + tail_time]; the structure alone (the same extracted section, the
// same delayed ground motions) is integrated first from t = 0 to t_d - lead_time, and the
// coupled run continues from that state (DOFs and the supports' tri-linear histories). The
// train starts in its static equilibrium, moved rigidly with the deck under each body
// (lateral displacement and velocity, yaw = the deck's slope). That start is a transient;
// tests/coupled_run_test.cpp shows how little the verdicts change when lead_time grows.
//
// The section: the line rows that the train passes over during the run, plus
// section_margin each side, then a pre-run and a post-run (extract_section). Rails:
// RailModel::deck (default: rails follow the deck, track/deck_rails.h) or RailModel::beam
// (rail beams on fasteners over the whole section, track/rail_track.h; costly; or, with
// rail_window_margin > 0, over a window that moves with the train).
//
// Verdicts per car (model.md section 7): derailment when a wheel's lateral displacement
// relative to its rail first exceeds the limit (70 mm), with the mode; deviation when one of
// its wheels passes the guide device (post-derailment model); maxima of lateral displacement
// and rise; the largest post-derailment contact forces (the wheel-sleeper impact that is
// compared with the sleeper's 900 kN flexural limit). A car's verdict belongs to the
// evaluation unit it covers at t_d.
//
// Early stop: with stop_when_settled, the run stops as soon as every car in `watch` has
// derailed and (when deviation is watched for it) deviated: nothing later can change them.
// Deviation is watched for a car when watch_deviation is set and, if watch_deviation_cars
// is not empty, its entry is true (a PGA search whose unit already knows its deviation
// bracket at this level needs only the car's derailment: the run need not go on after it).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "railquake/vehicle/derailment_monitor.h"
#include "railquake/contact/post_derailment.h"
#include "railquake/integrators/ida.h"
#include "railquake/integrators/integrator_choice.h"
#include "railquake/integrators/newmark.h"
#include "railquake/integrators/run_summary.h"
#include "railquake/seismic/ground_motion.h"
#include "railquake/structure/line.h"
#include "railquake/structure/viaduct.h"
#include "railquake/system/assembler.h"
#include "railquake/track/deck_rails.h"
#include "railquake/track/rail_track.h"
#include "railquake/vehicle/car.h"

namespace railquake {

enum class RailModel { deck = 0, beam = 1 };
using CoupledIntegrator = IntegratorMethod;  // the one choice (integrators/integrator_choice.h)
const char* to_string(RailModel m);

struct CoupledRunOptions {
  VehicleParameters vehicle;
  int cars = 8;
  double speed = 75.0;  // m/s (270 km/h, parameters.md operation)
  int heading = 1;      // +1 runs in +x
  RailModel rails = RailModel::deck;
  DeckRailOptions deck;
  RailTrackOptions track;  // x_start/x_end (and window, below) are set from the section
  // Rail beams in a moving window (RailWindowOptions, track/rail_track.h): > 0 models the
  // rail only from rail_window_margin behind the last wheel to rail_window_margin ahead of
  // the first, stepping by rail_window_block along with the train; 0 (the default): rail
  // beams over the whole section. RailModel::beam only.
  double rail_window_margin = 0.0;  // m
  double rail_window_block = 10.0;  // m
  // Rail beams: their DOFs in IDA's local error test (true), or out of it (false, the
  // default: System::exclude_from_error_test), so that the steps follow the wheels and the
  // structure, not the rail's own kHz vibration under them; the rail is then held by the
  // Newton convergence test and through the wheels, which are in the test. Measured on the
  // 8-car sub case over the whole rail beams (benchmarks/beam-window, results/beam_window:
  // beam against beam_tested): 3.9x fewer steps, 1.8x less CPU, each car's maximum lateral
  // displacement within 0.05 mm and its rise within 0.13 mm of the rails in the test.
  bool rail_error_test = false;
  ViaductOptions viaduct;
  bool post_derailment = true;
  PostDerailmentParameters post;
  CoupledIntegrator integrator = CoupledIntegrator::ida;
  IdaOptions ida;          // t_start/t_end set per run
  NewmarkOptions newmark;  // t_start/t_end set per run
  IdaOptions precursor;    // the structure-only run before the coupled one
  DerailmentMonitorOptions monitor;
  double lead_time = 3.0;  // s before t_d
  double tail_time = 3.0;  // s after t_d
  double section_margin = 30.0;  // m of line beyond the train's extent during the run
  double run_length = 200.0;     // pre-run and post-run [m]
  // A PGA search (study/pga_limit.h) runs an IDA failure again once with Newmark on the same
  // residual; false keeps the failure (a study file's run: {fallback: none}).
  bool newmark_after_ida_failure = true;
  CoupledRunOptions();
  // false with a message naming the option: cars 1..16, speed >= 0, heading +-1, lead and
  // tail >= 0 with lead + tail > 0, margins >= 0, and the nested options' own IsValid.
  bool IsValid(std::string* error) const;
};

struct CoupledCase {
  const Line* line = nullptr;            // the whole line
  const GroundMotion* ground = nullptr;  // processed (baseline-corrected) and scaled
  double dominance_time = 0.0;           // t_d [s]
  double x_front_at_dominance = 0.0;     // first car's centre at t_d
  std::vector<bool> watch;               // per car: verdict still needed (empty = all)
  bool watch_deviation = true;
  std::vector<bool> watch_deviation_cars;  // per car (empty = every watched car)
  bool stop_when_settled = false;
  // Optional time series (studies.md "time series", paper Fig. 8): every output step, the
  // car `series_car`'s body y and roll, and per wheelset of it the deck and wheel lateral
  // displacement, the wheel rise; -1 = none.
  int series_car = -1;
  double series_interval = 0.005;
};

struct CarVerdict {
  double x_at_dominance = 0.0;  // the car's centre at t_d
  double max_lateral_displacement = 0.0;  // max over its wheels of |y - y_R| [m]
  double max_rise = 0.0;                  // [m]
  bool derailed = false;
  double derailed_at = -1.0;
  DerailmentMode mode = DerailmentMode::none;       // lower/upper-centre rolling (phase)
  DerailmentCriterion criterion = DerailmentCriterion::none;  // which fired first
  DerailmentMode mechanism = DerailmentMode::none;  // rocking, flange_climb, ... (derailment_monitor.h)
  bool switched = false;   // a wheel switched to the post-derailment model
  bool deviated = false;
  double deviated_at = -1.0;
  double guide_hit_at = -1.0;  // first contact of one of its wheels with the guide device [s]
  double max_surface_force = 0.0, max_guide_force = 0.0, max_rail_force = 0.0;  // [N]
};

struct SeriesSample {
  double t = 0.0;
  double body_y = 0.0, body_roll = 0.0, deck_under_body = 0.0;
  std::vector<double> wheel_lateral;  // per wheel of the car, relative to its rail [m]
  std::vector<double> wheel_rise;     // per wheel [m]
};

struct CoupledRunResult {
  std::vector<CarVerdict> cars;
  RunSummary summary;    // the coupled run
  RunSummary precursor;  // the structure alone up to t_d - lead_time
  int dofs = 0;          // of the coupled system
  double t_start = 0.0, t_end = 0.0;
  double x_section_start = 0.0, x_section_end = 0.0;
  bool stopped_early = false;
  double wall_seconds = 0.0;
  std::vector<SeriesSample> series;
};

struct CoupledModel;  // structure, rails and train in one system (coupled_run.cpp)

// The coupled system of a case at the start of its window (the structure's precursor run,
// the train's statics, the train placed on the moved deck): what run_coupled integrates,
// for a caller that integrates it itself (problem/problem.h). When ok is false, failure
// says why (the precursor or the statics failed) and only the window is set.
struct CoupledStart {
  bool ok = false;
  RunSummary failure;
  RunSummary precursor;
  double t_start = 0.0, t_end = 0.0;
  double x_section_start = 0.0, x_section_end = 0.0;
  std::shared_ptr<CoupledModel> model;
  std::shared_ptr<Assembler> assembler;  // over model's system
  std::vector<double> y, yp;             // the state at t_start
  System& system();
  const TrainHandles& train() const;
};
// std::invalid_argument as run_coupled.
CoupledStart prepare_coupled(const CoupledCase& c, const CoupledRunOptions& options);

// std::invalid_argument for invalid options or case (null line or ground, watch of the wrong
// size, a train that leaves the line during the run). Solver failures are reported in the
// result's summary (never thrown).
CoupledRunResult run_coupled(const CoupledCase& c, const CoupledRunOptions& options);

}  // namespace railquake
