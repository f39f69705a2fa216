#include "railquake/study/study_engine.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "railquake/io/model_file.h"
#include "railquake/seismic/motion_processing.h"

namespace railquake {

const char* to_string(CaseState s) {
  switch (s) {
    case CaseState::missing: return "missing";
    case CaseState::running: return "interrupted";
    case CaseState::stale: return "stale";
    case CaseState::done: return "done";
    case CaseState::failed: return "failed";
  }
  return "?";
}

bool StudyRunOptions::IsValid(std::string* error) const {
  if (jobs < 1) {
    if (error) *error = "jobs must be >= 1";
    return false;
  }
  return true;
}

std::string motion_hash(const FragilityStudy& st, std::size_t motion) {
  return hash_hex(fnv1a64(railquake_code_identity() + "\nmotion:" + st.motions.at(motion).input_text));
}

std::vector<StudyCase> plan_study(const FragilityStudy& st) {
  std::vector<StudyCase> out;
  const std::vector<StudyVariant> variants = st.effective_variants();
  for (std::size_t v = 0; v < variants.size(); ++v) {
    const CoupledRunOptions& run = variants[v].run;
    const std::size_t n = plan_sub_cases(st.line, run.vehicle.car_length, run.cars, run.heading).size();
    std::vector<int> chosen = st.sub_cases;
    if (chosen.empty())
      for (int k = 0; k < static_cast<int>(n); ++k) chosen.push_back(k);
    for (std::size_t m = 0; m < st.motions.size(); ++m)
      for (int k : chosen) {
        StudyCase c;
        c.variant = v;
        c.motion = m;
        c.sub_case = k;
        c.key = case_key(variants[v].name, st.motions[m].name, k);
        c.input_hash = hash_hex(fnv1a64(railquake_code_identity() + "\nstudy:" + st.input_text + "\nvariant:" +
                                        variants[v].input_text + "\nmotion:" + st.motions[m].input_text +
                                        "\nsub_case:" + std::to_string(k)));
        out.push_back(std::move(c));
      }
  }
  return out;
}

std::vector<CaseStatusRow> study_status(const FragilityStudy& st, const StudyStore& store) {
  std::map<std::string, StoredCase> rows;
  for (StoredCase& c : store.list()) rows.emplace(c.key, std::move(c));
  std::vector<CaseStatusRow> out;
  for (const StudyCase& c : plan_study(st)) {
    CaseStatusRow r;
    r.planned = c;
    if (auto it = rows.find(c.key); it != rows.end()) {
      r.stored = it->second;
      if (it->second.input_hash != c.input_hash)
        r.state = CaseState::stale;
      else
        r.state = it->second.status == CaseStatus::done     ? CaseState::done
                  : it->second.status == CaseStatus::failed ? CaseState::failed
                                                            : CaseState::running;
    }
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<StudyCase> pending_cases(const FragilityStudy& st, const StudyStore& store, bool retry_failed) {
  std::vector<StudyCase> out;
  for (const CaseStatusRow& r : study_status(st, store))
    if (r.state != CaseState::done && (r.state != CaseState::failed || retry_failed)) out.push_back(r.planned);
  return out;
}

LoadedMotion load_study_motion(const FragilityStudy& st, std::size_t motion) {
  const FragilityMotion& fm = st.motions.at(motion);
  LoadedMotion m;
  m.ground = load_motion(fm.spec);
  const IntensityMeasures im = intensity_measures(m.ground);
  m.info.name = fm.name;
  m.info.input_hash = motion_hash(st, motion);
  m.info.pga = im.pga;
  m.info.pgv = im.pgv;
  m.info.dominance_time = dominance_time_of(fm.spec, m.ground);
  return m;
}

StoredCase run_case(const FragilityStudy& st, const StudyCase& c, const LoadedMotion& m, const std::string& worker,
                    const std::function<void(const SearchRun&)>& on_run) {
  const std::vector<StudyVariant> variants = st.effective_variants();
  const StudyVariant& v = variants.at(c.variant);
  const std::vector<SubCase> plan = plan_sub_cases(st.line, v.run.vehicle.car_length, v.run.cars, v.run.heading);
  const SubCase& sc = plan.at(static_cast<std::size_t>(c.sub_case));
  StoredCase out = started_case(st, c, worker);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    out.result = search_pga_limit(st.line, m.ground, m.info.dominance_time, sc, v.run, st.search, on_run);
  } catch (const std::exception& e) {  // never lose the others: the case is failed, with why
    out.result = SubCaseResult{};
    out.result.sub_case = sc;
    out.result.failure = e.what();
    for (int u = 0; u < sc.owned_units; ++u) {
      UnitLimit ul;
      ul.unit = sc.first_owned + u;
      ul.x_centre = unit_centre(st.line, ul.unit, v.run.vehicle.car_length);
      ul.failed = true;
      out.result.units.push_back(ul);
    }
  }
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.result.wall_seconds = out.wall_seconds;
  out.status = out.result.failure.empty() ? CaseStatus::done : CaseStatus::failed;
  out.reason = out.result.failure;
  return out;
}

StoredCase started_case(const FragilityStudy& st, const StudyCase& c, const std::string& worker) {
  StoredCase s;
  s.key = c.key;
  s.variant = st.effective_variants().at(c.variant).name;
  s.motion = st.motions.at(c.motion).name;
  s.sub_case = c.sub_case;
  s.input_hash = c.input_hash;
  s.code_version = railquake_code_identity();
  s.seed = st.motions.at(c.motion).spec.synthesis.empty() ? 0 : st.motions.at(c.motion).spec.seed;
  s.worker = worker;
  s.status = CaseStatus::running;
  return s;
}

StudyRunSummary run_study(const FragilityStudy& st, StudyStore& store, const StudyRunOptions& o,
                          const std::function<void(const FragilityProgress&)>& progress) {
  std::string why;
  if (!st.IsValid(&why)) throw std::invalid_argument("study: " + why);
  if (!o.IsValid(&why)) throw std::invalid_argument("study run: " + why);
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  store.set_meta("study", st.name);
  store.set_meta("study_file", st.file);
  const std::vector<StudyCase> plan = plan_study(st);
  const std::vector<StudyCase> work = pending_cases(st, store, o.retry_failed);

  // Motions: loaded when a pending case needs them, or when the store lacks their measures.
  std::vector<std::optional<LoadedMotion>> motions(st.motions.size());
  for (std::size_t m = 0; m < st.motions.size(); ++m) {
    const bool needed = std::any_of(work.begin(), work.end(), [&](const StudyCase& c) { return c.motion == m; });
    const auto stored = store.motion(st.motions[m].name);
    if (needed || !stored || stored->input_hash != motion_hash(st, m)) {
      motions[m] = load_study_motion(st, m);
      store.put_motion(motions[m]->info);
    }
  }

  StudyRunSummary sum;
  sum.planned = static_cast<int>(plan.size());
  sum.reused = sum.planned - static_cast<int>(work.size());
  std::mutex lock;  // the store's one writer, and the progress report
  FragilityProgress pr;
  pr.total = sum.planned;
  pr.done = sum.reused;
  pr.reused = sum.reused;
  for (const CaseStatusRow& r : study_status(st, store))
    if (r.state == CaseState::failed && !o.retry_failed) ++pr.failures;
  std::atomic<std::size_t> next{0};
  // An exception in a worker (a StoreError on a full disk, a bad_alloc) must not terminate
  // the program from its thread: the first is kept, the others stop taking cases once
  // their current one is stored, and it is rethrown here after the join. The store keeps
  // every case committed before it.
  std::exception_ptr first_error;
  std::atomic<bool> abort{false};
  auto guarded = [&](auto&& body) {
    try {
      body();
    } catch (...) {
      std::lock_guard<std::mutex> g(lock);
      if (!first_error) first_error = std::current_exception();
      abort = true;
    }
  };
  auto worker = [&](int id) {
    for (std::size_t i = next++; i < work.size() && !abort; i = next++) {
      const StudyCase& c = work[i];
      const StoredCase started = started_case(st, c, "thread " + std::to_string(id));
      {
        std::lock_guard<std::mutex> g(lock);
        store.mark_running(started);
      }
      StoredCase done = run_case(st, c, *motions[c.motion], started.worker, [&](const SearchRun& run) {
        if (!progress) return;
        std::lock_guard<std::mutex> g(lock);
        FragilityProgress p = pr;
        p.elapsed = elapsed();
        p.run = &run;
        p.variant = started.variant;
        p.motion = started.motion;
        p.sub_case = c.sub_case;
        progress(p);
      });
      std::lock_guard<std::mutex> g(lock);
      store.commit(done);
      ++pr.done;
      ++sum.computed;
      if (done.status == CaseStatus::failed) ++pr.failures;
      pr.elapsed = elapsed();
      if (progress) progress(pr);
    }
  };
  const int n = std::max(1, std::min<int>(o.jobs, static_cast<int>(work.size())));
  if (!work.empty()) {
    std::vector<std::thread> pool;
    for (int k = 0; k < n; ++k) pool.emplace_back([&, k] { guarded([&] { worker(k); }); });
    for (auto& t : pool) t.join();
  }
  if (first_error) std::rethrow_exception(first_error);
  sum.failed = pr.failures;
  sum.wall_seconds = elapsed();
  return sum;
}

ComposedStudy compose_study(const FragilityStudy& st, const StudyStore& store) {
  const std::vector<StudyVariant> variants = st.effective_variants();
  ComposedStudy out;
  std::map<std::pair<std::size_t, std::size_t>, std::size_t> index;
  for (std::size_t v = 0; v < variants.size(); ++v)
    for (std::size_t m = 0; m < st.motions.size(); ++m) {
      FragilityMotionResult r;
      r.variant = variants[v].name;
      r.name = st.motions[m].name;
      const auto info = store.motion(r.name);
      if (info && info->input_hash == motion_hash(st, m)) {
        r.pga = info->pga;
        r.pgv = info->pgv;
        r.dominance_time = info->dominance_time;
      }
      index[{v, m}] = out.results.size();
      out.results.push_back(std::move(r));
    }
  for (const StudyCase& c : plan_study(st)) {
    const auto row = store.find(c.key);
    if (!row || row->input_hash != c.input_hash || row->status == CaseStatus::running) {
      out.missing.push_back(c.key);
      continue;
    }
    const CoupledRunOptions& run = variants[c.variant].run;
    FragilityMotionResult& r = out.results[index.at({c.variant, c.motion})];
    SubCaseResult s = row->result;
    s.sub_case = plan_sub_cases(st.line, run.vehicle.car_length, run.cars, run.heading).at(static_cast<std::size_t>(c.sub_case));
    r.wall_seconds += s.wall_seconds;
    r.sub_cases.push_back(std::move(s));
  }
  for (FragilityMotionResult& r : out.results) compose_fragility(st, r);
  return out;
}

std::vector<FragilityMotionResult> run_fragility_study(const FragilityStudy& st, int jobs,
                                                       const std::function<void(const FragilityProgress&)>& progress) {
  StudyStore store(":memory:");
  StudyRunOptions o;
  o.jobs = std::max(1, jobs);
  run_study(st, store, o, progress);
  return compose_study(st, store).results;
}

StudyEstimate estimate_study(const FragilityStudy& st, const StudyStore* store) {
  StudyEstimate e;
  const std::vector<StudyCase> plan = plan_study(st);
  e.cases = static_cast<int>(plan.size());
  const double levels = st.search.num_levels();
  e.runs_per_case = st.search.method == PgaSearch::bracketing ? std::min(levels, 1.0 + 2.5 * std::log2(std::max(1.0, levels)))
                                                              : levels;
  std::vector<StudyCase> pending = plan;
  if (store) {
    pending = pending_cases(st, *store, false);
    double wall = 0.0;
    long runs = 0;
    for (const CaseStatusRow& r : study_status(st, *store))
      if (r.state == CaseState::done || r.state == CaseState::failed)
        if (const auto row = store->find(r.planned.key))
          for (const SearchRun& run : row->result.runs) {
            wall += run.wall_seconds;
            ++runs;
          }
    if (runs > 0) {
      e.measured = true;
      e.seconds_per_run = wall / static_cast<double>(runs);
    }
  }
  e.pending = static_cast<int>(pending.size());
  const std::vector<StudyVariant> variants = st.effective_variants();
  for (const StudyCase& c : pending) {
    const CoupledRunOptions& run = variants[c.variant].run;
    const double per_run = e.measured ? e.seconds_per_run : 1.2 * (run.lead_time + run.tail_time) * run.cars / 8.0;
    e.core_seconds += e.runs_per_case * per_run;
  }
  if (!e.measured && !pending.empty()) e.seconds_per_run = e.core_seconds / (e.runs_per_case * e.pending);
  return e;
}

}  // namespace railquake
