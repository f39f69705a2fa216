#include "railquake/study/fragility_engine.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <cstdio>

#include "railquake/io/model_file.h"
#include "railquake/seismic/motion_processing.h"

namespace railquake {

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

std::vector<CaseStatusRow> study_status(const FragilityStudy& st, const CaseStore& store) {
  std::map<std::string, StoredCase> rows;
  for (StoredCase& c : list_fragility_cases(store)) rows.emplace(c.key, std::move(c));
  std::vector<CaseStatusRow> out;
  for (const StudyCase& c : plan_study(st)) {
    CaseStatusRow r;
    r.planned = c;
    if (auto it = rows.find(c.key); it != rows.end()) r.stored = it->second;
    const CaseRecord record = r.stored ? record_of(*r.stored) : CaseRecord{};
    r.state = case_state({c.key, c.input_hash}, r.stored ? &record : nullptr, "fragility");
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<StudyCase> pending_cases(const FragilityStudy& st, const CaseStore& store, bool retry_failed) {
  std::vector<StudyCase> out;
  for (const CaseStatusRow& r : study_status(st, store))
    if (needs_run(r.state, retry_failed)) out.push_back(r.planned);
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

// ---- The kind --------------------------------------------------------------------------

FragilityKind::FragilityKind(FragilityStudy study) : study_(std::move(study)) {
  std::string why;
  if (!study_.IsValid(&why)) throw std::invalid_argument("study: " + why);
  plan_ = plan_study(study_);
  for (std::size_t k = 0; k < plan_.size(); ++k) index_[plan_[k].key] = k;
}

std::vector<PlannedCase> FragilityKind::plan() const {
  std::vector<PlannedCase> out;
  for (const StudyCase& c : plan_) out.push_back({c.key, c.input_hash});
  return out;
}

const StudyCase& FragilityKind::planned(const std::string& key) const { return plan_.at(index_.at(key)); }

void FragilityKind::create_tables(CaseStore& store) const { create_fragility_tables(store); }

void FragilityKind::start_rows(CaseStore& store, const PlannedCase& c) const {
  write_fragility_rows(store, started_case(study_, planned(c.key), ""));
}

void FragilityKind::write_rows(CaseStore& store, const PlannedCase&, const CaseOutcome& outcome) const {
  write_fragility_rows(store, decode_case(outcome.payload));
}

void FragilityKind::prepare(CaseStore& store, const std::vector<PlannedCase>& pending) {
  // Motions: loaded when a pending case needs them, or when the store lacks their measures.
  for (std::size_t m = 0; m < study_.motions.size(); ++m) {
    const bool needed = std::any_of(pending.begin(), pending.end(),
                                    [&](const PlannedCase& c) { return planned(c.key).motion == m; });
    const auto stored = stored_motion(store, study_.motions[m].name);
    if (needed || !stored || stored->input_hash != motion_hash(study_, m)) put_motion(store, motion(m).info);
  }
}

const LoadedMotion& FragilityKind::motion(std::size_t m) const {
  // One load per motion, whichever thread asks first; the others wait for it (the map's
  // entries never move, and a loaded motion is only read).
  std::unique_lock<std::mutex> g(motions_lock_);
  auto it = motions_.find(m);
  if (it == motions_.end()) it = motions_.emplace(m, std::make_shared<const LoadedMotion>(load_study_motion(study_, m))).first;
  return *it->second;
}

CaseOutcome FragilityKind::run_case(const PlannedCase& pc, const CaseContext& context) const {
  const StudyCase& c = planned(pc.key);
  const std::string variant = study_.effective_variants().at(c.variant).name, motion_name = study_.motions.at(c.motion).name;
  const StoredCase done = railquake::run_case(study_, c, motion(c.motion), context.worker, [&](const SearchRun& run) {
    if (!context.note) return;
    char line[1024];
    std::snprintf(line, sizeof line, "    %s%s%s sub case %d: %.0f gal: %s%s, %d derailed, %d deviated%s, %ld steps, %.1f s",
                  variant.c_str(), variant.empty() ? "" : " ", motion_name.c_str(), c.sub_case, 100 * run.pga,
                  run.ok ? "ok" : run.message.c_str(), run.ida_failure.empty() ? "" : " (IDA failed, run again with Newmark)",
                  run.derailed, run.deviated, run.stopped_early ? " (stopped early)" : "", run.steps, run.wall_seconds);
    context.note(line);
  });
  CaseOutcome out;
  out.status = done.status;
  out.reason = done.reason;
  out.wall_seconds = done.wall_seconds;
  out.payload = encode_case(done);
  return out;
}

StudyRunSummary run_study(const FragilityStudy& st, CaseStore& store, const StudyRunOptions& o,
                          const std::function<void(const StudyProgress&)>& progress) {
  FragilityKind kind(st);
  return run_study(kind, store, o, progress);
}

ComposedStudy compose_study(const FragilityStudy& st, const CaseStore& store) {
  const std::vector<StudyVariant> variants = st.effective_variants();
  ComposedStudy out;
  std::map<std::pair<std::size_t, std::size_t>, std::size_t> index;
  for (std::size_t v = 0; v < variants.size(); ++v)
    for (std::size_t m = 0; m < st.motions.size(); ++m) {
      FragilityMotionResult r;
      r.variant = variants[v].name;
      r.name = st.motions[m].name;
      const auto info = stored_motion(store, r.name);
      if (info && info->input_hash == motion_hash(st, m)) {
        r.pga = info->pga;
        r.pgv = info->pgv;
        r.dominance_time = info->dominance_time;
      }
      index[{v, m}] = out.results.size();
      out.results.push_back(std::move(r));
    }
  for (const StudyCase& c : plan_study(st)) {
    const auto row = find_fragility_case(store, c.key);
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
                                                       const std::function<void(const StudyProgress&)>& progress) {
  FragilityStore store(":memory:");
  StudyRunOptions o;
  o.jobs = std::max(1, jobs);
  run_study(st, store, o, progress);
  return compose_study(st, store).results;
}

StudyEstimate estimate_study(const FragilityStudy& st, const CaseStore* store) {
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
        if (const auto row = find_fragility_case(*store, r.planned.key))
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
