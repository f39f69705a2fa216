#include "railquake/study/pga_limit.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "railquake/seismic/motion_processing.h"

namespace railquake {

const char* to_string(PgaSearch s) { return s == PgaSearch::stepwise ? "stepwise" : "bracketing"; }

bool PgaSearchOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) { if (error) *error = m; return false; };
  if (!(pga_min > 0.0) || !std::isfinite(pga_min)) return fail("pga_min must be > 0");
  if (!(pga_max >= pga_min) || !std::isfinite(pga_max)) return fail("pga_max must be >= pga_min");
  if (!(step > 0.0) || !std::isfinite(step)) return fail("step must be > 0");
  if ((pga_max - pga_min) / step > 999.0 + 1e-9) return fail("more than 1000 PGA levels: raise step");
  if (method != PgaSearch::stepwise && method != PgaSearch::bracketing) return fail("unknown search method");
  return true;
}

int PgaSearchOptions::num_levels() const {
  return static_cast<int>(std::floor((pga_max - pga_min) / step + 1e-9)) + 1;
}

double evaluation_start(const Line& line) {
  if (line.blocks.empty()) return 0.0;
  const StructureBlock& b = line.blocks.front();
  return b.type == BlockType::pre_run ? b.x_end() : b.x_start;
}

double evaluation_end(const Line& line) {
  if (line.blocks.empty()) return 0.0;
  const StructureBlock& b = line.blocks.back();
  return b.type == BlockType::post_run ? b.x_start : b.x_end();
}

double unit_centre(const Line& line, int unit, double unit_length) {
  return evaluation_start(line) + (unit + 0.5) * unit_length;
}

int num_units(const Line& line, double unit_length) {
  if (!(unit_length > 0.0)) throw std::invalid_argument("unit_length must be > 0");
  const double span = evaluation_end(line) - evaluation_start(line);
  return span > 0.0 ? static_cast<int>(std::floor(span / unit_length + 1e-9)) : 0;
}

std::vector<SubCase> plan_sub_cases(const Line& line, double unit_length, int cars, int heading) {
  const int n_units = num_units(line, unit_length);
  if (cars < 1) throw std::invalid_argument("sub cases: cars must be >= 1");
  if (n_units < cars)
    throw std::invalid_argument("sub cases: the line has " + std::to_string(n_units) + " units of " +
                                std::to_string(unit_length) + " m, fewer than the " + std::to_string(cars) + " cars");
  if (heading != 1 && heading != -1) throw std::invalid_argument("sub cases: heading must be +1 or -1");
  std::vector<SubCase> out;
  for (int k = 0; k * cars < n_units; ++k) {
    SubCase s;
    s.index = k;
    s.first_owned = k * cars;
    s.owned_units = std::min(cars, n_units - s.first_owned);
    s.first_unit = std::min(s.first_owned, n_units - cars);
    auto centre = [&](int u) { return unit_centre(line, u, unit_length); };
    for (int c = 0; c < cars; ++c)
      s.car_unit.push_back(heading > 0 ? s.first_unit + cars - 1 - c : s.first_unit + c);
    s.x_front_at_dominance = centre(s.car_unit.front());
    out.push_back(std::move(s));
  }
  return out;
}

namespace {

// One bracket and one run at level m: a verdict that happened closes it from above, "did not
// happen" from below only when the run completed. True when the run left it unknown.
bool settle_bracket(PgaBracket& b, int m, bool complete, bool happened) {
  if (!b.contains(m)) return false;
  if (happened) {
    b.hi = m;
  } else if (complete) {
    b.lo = m;
  } else {
    return true;
  }
  return false;
}

}  // namespace

bool settle_unit(PgaBracket& der, PgaBracket& dev, UnitLimit& u, int m, bool complete, bool derailed,
                 bool deviated) {
  if (u.failed) return false;
  if (settle_bracket(der, m, complete, derailed)) {
    u.failed = true;
    return true;
  }
  if (!u.deviation_failed && settle_bracket(dev, m, complete, deviated)) {
    u.deviation_failed = true;
    return true;
  }
  return false;
}

namespace {

// One sub case's search (search_pga_limit) in named steps: the coupled case of a level, a
// run with its Newmark retry, what the run settles per unit, and the two search orders.
class SubCaseSearch {
 public:
  SubCaseSearch(const Line& line, const GroundMotion& base, double t_d, const SubCase& sc, const CoupledRunOptions& run,
                const PgaSearchOptions& search, const std::function<void(const SearchRun&)>& on_run)
      : line_(line), base_(base), t_d_(t_d), sc_(sc), run_(run), search_(search), on_run_(on_run) {
    std::string why;
    if (!search.IsValid(&why)) throw std::invalid_argument("PGA search: " + why);
    if (static_cast<int>(sc.car_unit.size()) != run.cars)
      throw std::invalid_argument("PGA search: the sub case was planned for another number of cars");
    pga0_ = intensity_measures(base).pga;
    if (!(pga0_ > 0.0)) throw std::invalid_argument("PGA search: the motion has zero PGA");
    K_ = search.num_levels();
    n_ = sc.owned_units;
    out_.sub_case = sc;
    car_of_.assign(static_cast<std::size_t>(n_), -1);
    for (int c = 0; c < run.cars; ++c) {
      const int j = sc.car_unit[static_cast<std::size_t>(c)] - sc.first_owned;
      if (j >= 0 && j < n_) car_of_[static_cast<std::size_t>(j)] = c;
    }
    out_.units.resize(static_cast<std::size_t>(n_));
    for (int j = 0; j < n_; ++j) {
      UnitLimit& u = out_.units[static_cast<std::size_t>(j)];
      u.unit = sc.first_owned + j;
      u.x_centre = unit_centre(line, u.unit, run.vehicle.car_length);
    }
    der_.assign(static_cast<std::size_t>(n_), PgaBracket{-1, K_});
    dev_ = der_;
    if (!search.deviation)
      for (auto& b : dev_) b = PgaBracket{K_ - 1, K_};  // closed: not searched
  }

  SubCaseResult run() {
    const auto wall0 = std::chrono::steady_clock::now();
    if (search_.method == PgaSearch::stepwise)
      search_stepwise();
    else
      search_bracketing();
    finish_limits();
    out_.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return std::move(out_);
  }

 private:
  // The coupled case of level m, watching the units whose brackets contain m.
  CoupledCase case_at(int m, const GroundMotion& g) const {
    CoupledCase cc;
    cc.line = &line_;
    cc.ground = &g;
    cc.dominance_time = t_d_;
    cc.x_front_at_dominance = sc_.x_front_at_dominance;
    cc.watch.assign(static_cast<std::size_t>(run_.cars), false);
    cc.watch_deviation_cars.assign(static_cast<std::size_t>(run_.cars), false);
    for (int j = 0; j < n_; ++j) {
      const auto J = static_cast<std::size_t>(j);
      const UnitLimit& u = out_.units[J];
      if (u.failed) continue;
      const bool deviation = !u.deviation_failed && dev_[J].contains(m);
      const auto car = static_cast<std::size_t>(car_of_[J]);
      if (der_[J].contains(m) || deviation) cc.watch[car] = true;
      if (deviation) cc.watch_deviation_cars[car] = true;
    }
    cc.watch_deviation = search_.deviation;
    cc.stop_when_settled = true;
    return cc;
  }

  static CoupledRunResult attempt(const CoupledCase& cc, const CoupledRunOptions& o) {
    CoupledRunResult r;
    try {
      r = run_coupled(cc, o);
    } catch (const std::exception& e) {
      r.summary.reason = TerminationReason::solver_failure;
      r.summary.message = e.what();
    }
    return r;
  }

  // The run, and once again with Newmark when IDA failed: any IDA failure, as the README
  // says, also one before the first step (the consistent initial condition, an exception in
  // setting up), which the retry skipped while it asked for steps > 0. Invalid options are
  // not a failure of IDA.
  CoupledRunResult run_with_fallback(const CoupledCase& cc, SearchRun& rec) const {
    CoupledRunResult r = attempt(cc, run_);
    rec.integrator = to_string(run_.integrator);
    if (!r.summary.ok() && r.summary.reason == TerminationReason::solver_failure &&
        run_.integrator == CoupledIntegrator::ida && run_.newmark_after_ida_failure) {
      rec.ida_failure = r.summary.message;
      const double ida_wall = r.wall_seconds;
      CoupledRunOptions nm = run_;
      nm.integrator = CoupledIntegrator::newmark;
      r = attempt(cc, nm);
      r.wall_seconds += ida_wall;
      rec.integrator = "newmark";
    }
    return r;
  }

  // A failed run still settles what happened before it stopped: a car that had derailed
  // (deviated) has derailed (deviated) at this level. "Not derailed" is known only from a
  // run that completed (or stopped once everything watched was settled).
  void settle(int m, const CoupledRunResult& r, bool complete, double pga) {
    bool unsettled = false;
    for (int j = 0; j < n_; ++j) {
      const auto J = static_cast<std::size_t>(j);
      UnitLimit& u = out_.units[J];
      if (u.failed) continue;
      const auto car = static_cast<std::size_t>(car_of_[J]);
      const bool have = car < r.cars.size();
      const bool derailed = have && r.cars[car].derailed, deviated = have && r.cars[car].deviated;
      const int der_hi = der_[J].hi, dev_hi = dev_[J].hi;
      if (settle_unit(der_[J], dev_[J], u, m, complete, derailed, deviated)) unsettled = true;
      if (der_[J].hi != der_hi) u.mode = r.cars[car].mode;
      if (dev_[J].hi != dev_hi) u.max_surface_force = r.cars[car].max_surface_force;
    }
    if (unsettled && out_.failure.empty())
      out_.failure = "PGA " + std::to_string(pga) + " m/s2: " + to_string(r.summary.reason) + ": " + r.summary.message;
  }

  // One run at level m. Returns false if it failed.
  bool run_level(int m) {
    const double pga = search_.level(m);
    const GroundMotion g = scale(base_, pga / pga0_);
    const CoupledCase cc = case_at(m, g);
    SearchRun rec;
    rec.pga = pga;
    const CoupledRunResult r = run_with_fallback(cc, rec);
    out_.dofs = std::max(out_.dofs, r.dofs);
    rec.ok = r.summary.ok();
    rec.message = r.summary.message;
    rec.stopped_early = r.stopped_early;
    rec.steps = static_cast<long>(r.summary.steps);
    rec.wall_seconds = r.wall_seconds;
    for (const CarVerdict& v : r.cars) {
      rec.derailed += v.derailed ? 1 : 0;
      rec.deviated += v.deviated ? 1 : 0;
    }
    out_.runs.push_back(rec);
    if (on_run_) on_run_(rec);
    settle(m, r, rec.ok, pga);
    return rec.ok;
  }

  bool any_open() const {
    for (int j = 0; j < n_; ++j) {
      const auto J = static_cast<std::size_t>(j);
      const UnitLimit& u = out_.units[J];
      if (!u.failed && (der_[J].open() || (!u.deviation_failed && dev_[J].open()))) return true;
    }
    return false;
  }

  // Levels upwards; a unit is decided at its first failing level (its bracket closes from
  // above as lo climbs to m - 1). Everything below m + 1 is then known for the watched units:
  // a unit still open whose hi is K at the top level stays "none up to pga_max".
  void search_stepwise() {
    for (int m = 0; m < K_ && any_open(); ++m) run_level(m);
    for (int j = 0; j < n_; ++j) {
      const auto J = static_cast<std::size_t>(j);
      if (der_[J].hi == K_) der_[J].lo = K_ - 1;
      if (dev_[J].hi == K_) dev_[J].lo = K_ - 1;
    }
  }

  // The middle of the widest open bracket (lowest unit first on ties; derailment before
  // deviation); -1 when none is open.
  int widest_bracket_middle() const {
    int best = -1, width = 0;
    for (int j = 0; j < n_; ++j) {
      const auto J = static_cast<std::size_t>(j);
      const UnitLimit& u = out_.units[J];
      if (u.failed) continue;
      for (const PgaBracket* b : {&der_[J], &dev_[J]}) {
        if (b == &dev_[J] && u.deviation_failed) continue;
        const int w = b->hi - b->lo;
        if (b->open() && w > width) {
          width = w;
          best = (b->lo + b->hi) / 2;
        }
      }
    }
    return best;
  }

  // The top level first, then bisection of the widest open bracket.
  void search_bracketing() {
    run_level(K_ - 1);
    while (any_open()) {
      const int best = widest_bracket_middle();
      if (best < 0) break;
      run_level(best);
    }
  }

  void finish_limits() {
    for (int j = 0; j < n_; ++j) {
      const auto J = static_cast<std::size_t>(j);
      UnitLimit& u = out_.units[J];
      if (u.failed) continue;
      u.pga_derailment = der_[J].hi < K_ ? search_.level(der_[J].hi) : kNoLimit;
      u.safe_derailment = der_[J].lo >= 0 ? search_.level(der_[J].lo) : 0.0;
      u.pga_deviation =
          search_.deviation && !u.deviation_failed && dev_[J].hi < K_ ? search_.level(dev_[J].hi) : kNoLimit;
    }
  }

  const Line& line_;
  const GroundMotion& base_;
  double t_d_;
  const SubCase& sc_;
  const CoupledRunOptions& run_;
  const PgaSearchOptions& search_;
  const std::function<void(const SearchRun&)>& on_run_;
  double pga0_ = 0.0;
  int K_ = 0, n_ = 0;
  SubCaseResult out_;
  std::vector<int> car_of_;
  std::vector<PgaBracket> der_, dev_;
};

}  // namespace

SubCaseResult search_pga_limit(const Line& line, const GroundMotion& base, double t_d, const SubCase& sc,
                               const CoupledRunOptions& run, const PgaSearchOptions& search,
                               const std::function<void(const SearchRun&)>& on_run) {
  return SubCaseSearch(line, base, t_d, sc, run, search, on_run).run();
}

}  // namespace railquake
