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

SubCaseResult search_pga_limit(const Line& line, const GroundMotion& base, double t_d, const SubCase& sc,
                               const CoupledRunOptions& run, const PgaSearchOptions& search,
                               const std::function<void(const SearchRun&)>& on_run) {
  const auto wall0 = std::chrono::steady_clock::now();
  std::string why;
  if (!search.IsValid(&why)) throw std::invalid_argument("PGA search: " + why);
  if (static_cast<int>(sc.car_unit.size()) != run.cars)
    throw std::invalid_argument("PGA search: the sub case was planned for another number of cars");
  const double pga0 = intensity_measures(base).pga;
  if (!(pga0 > 0.0)) throw std::invalid_argument("PGA search: the motion has zero PGA");
  const int K = search.num_levels();
  const double unit_length = run.vehicle.car_length;

  SubCaseResult out;
  out.sub_case = sc;
  const int n = sc.owned_units;
  std::vector<int> car_of(static_cast<std::size_t>(n), -1);
  for (int c = 0; c < run.cars; ++c) {
    const int j = sc.car_unit[static_cast<std::size_t>(c)] - sc.first_owned;
    if (j >= 0 && j < n) car_of[static_cast<std::size_t>(j)] = c;
  }
  out.units.resize(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    UnitLimit& u = out.units[static_cast<std::size_t>(j)];
    u.unit = sc.first_owned + j;
    u.x_centre = unit_centre(line, u.unit, unit_length);
  }
  std::vector<PgaBracket> der(static_cast<std::size_t>(n), PgaBracket{-1, K}), dev = der;
  if (!search.deviation)
    for (auto& b : dev) b = PgaBracket{K - 1, K};  // closed: not searched

  // One run at level m, watching the units whose brackets contain m. Returns false if it failed.
  auto run_level = [&](int m) {
    const double pga = search.level(m);
    const GroundMotion g = scale(base, pga / pga0);
    CoupledCase cc;
    cc.line = &line;
    cc.ground = &g;
    cc.dominance_time = t_d;
    cc.x_front_at_dominance = sc.x_front_at_dominance;
    cc.watch.assign(static_cast<std::size_t>(run.cars), false);
    for (int j = 0; j < n; ++j) {
      const auto J = static_cast<std::size_t>(j);
      const UnitLimit& u = out.units[J];
      if (u.failed) continue;
      const bool need = der[J].contains(m) || (!u.deviation_failed && dev[J].contains(m));
      if (need) cc.watch[static_cast<std::size_t>(car_of[J])] = true;
    }
    cc.watch_deviation = search.deviation;
    cc.stop_when_settled = true;
    SearchRun rec;
    rec.pga = pga;
    auto attempt = [&](const CoupledRunOptions& o) {
      CoupledRunResult r;
      try {
        r = run_coupled(cc, o);
      } catch (const std::exception& e) {
        r.summary.reason = TerminationReason::solver_failure;
        r.summary.message = e.what();
      }
      return r;
    };
    CoupledRunResult r = attempt(run);
    rec.integrator = to_string(run.integrator);
    // Any IDA failure is run again with Newmark, as the README says: also one before the
    // first step (the consistent initial condition, an exception in setting up), which the
    // retry skipped while it asked for steps > 0. Invalid options are not a failure of IDA.
    if (!r.summary.ok() && r.summary.reason == TerminationReason::solver_failure &&
        run.integrator == CoupledIntegrator::ida && run.newmark_after_ida_failure) {
      rec.ida_failure = r.summary.message;
      const double ida_wall = r.wall_seconds;
      CoupledRunOptions nm = run;
      nm.integrator = CoupledIntegrator::newmark;
      r = attempt(nm);
      r.wall_seconds += ida_wall;
      rec.integrator = "newmark";
    }
    out.dofs = std::max(out.dofs, r.dofs);
    rec.ok = r.summary.ok();
    rec.message = r.summary.message;
    rec.stopped_early = r.stopped_early;
    rec.steps = static_cast<long>(r.summary.steps);
    rec.wall_seconds = r.wall_seconds;
    for (const CarVerdict& v : r.cars) {
      rec.derailed += v.derailed ? 1 : 0;
      rec.deviated += v.deviated ? 1 : 0;
    }
    out.runs.push_back(rec);
    if (on_run) on_run(rec);
    // A failed run still settles what happened before it stopped: a car that had derailed
    // (deviated) has derailed (deviated) at this level. "Not derailed" is known only from a
    // run that completed (or stopped once everything watched was settled).
    const bool complete = rec.ok;
    bool unsettled = false;
    for (int j = 0; j < n; ++j) {
      const auto J = static_cast<std::size_t>(j);
      UnitLimit& u = out.units[J];
      if (u.failed) continue;
      const auto car = static_cast<std::size_t>(car_of[J]);
      const bool have = car < r.cars.size();
      const bool derailed = have && r.cars[car].derailed, deviated = have && r.cars[car].deviated;
      const int der_hi = der[J].hi, dev_hi = dev[J].hi;
      if (settle_unit(der[J], dev[J], u, m, complete, derailed, deviated)) unsettled = true;
      if (der[J].hi != der_hi) u.mode = r.cars[car].mode;
      if (dev[J].hi != dev_hi) u.max_surface_force = r.cars[car].max_surface_force;
    }
    if (unsettled && out.failure.empty())
      out.failure = "PGA " + std::to_string(pga) + " m/s2: " + to_string(r.summary.reason) + ": " + r.summary.message;
    return complete;
  };

  auto any_open = [&] {
    for (int j = 0; j < n; ++j) {
      const auto J = static_cast<std::size_t>(j);
      const UnitLimit& u = out.units[J];
      if (!u.failed && (der[J].open() || (!u.deviation_failed && dev[J].open()))) return true;
    }
    return false;
  };

  if (search.method == PgaSearch::stepwise) {
    // Levels upwards; a unit is decided at its first failing level (its bracket closes from
    // above as lo climbs to m - 1).
    for (int m = 0; m < K && any_open(); ++m) {
      run_level(m);
      // Everything below m + 1 is now known for the watched units: a unit still open whose
      // hi is K at the top level stays "none up to pga_max".
    }
    for (int j = 0; j < n; ++j) {
      const auto J = static_cast<std::size_t>(j);
      if (der[J].hi == K) der[J].lo = K - 1;
      if (dev[J].hi == K) dev[J].lo = K - 1;
    }
  } else {
    run_level(K - 1);
    while (any_open()) {
      // The widest open bracket (lowest unit first on ties; derailment before deviation).
      int best = -1, width = 0;
      for (int j = 0; j < n; ++j) {
        const auto J = static_cast<std::size_t>(j);
        const UnitLimit& u = out.units[J];
        if (u.failed) continue;
        for (const PgaBracket* b : {&der[J], &dev[J]}) {
          if (b == &dev[J] && u.deviation_failed) continue;
          const int w = b->hi - b->lo;
          if (b->open() && w > width) {
            width = w;
            best = (b->lo + b->hi) / 2;
          }
        }
      }
      if (best < 0) break;
      run_level(best);
    }
  }
  for (int j = 0; j < n; ++j) {
    const auto J = static_cast<std::size_t>(j);
    UnitLimit& u = out.units[J];
    if (u.failed) continue;
    u.pga_derailment = der[J].hi < K ? search.level(der[J].hi) : kNoLimit;
    u.safe_derailment = der[J].lo >= 0 ? search.level(der[J].lo) : 0.0;
    u.pga_deviation = search.deviation && !u.deviation_failed && dev[J].hi < K ? search.level(dev[J].hi) : kNoLimit;
  }
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return out;
}

}  // namespace railquake
