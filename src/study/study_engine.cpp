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

namespace railquake {

void StudyKind::prepare(CaseStore&, const std::vector<PlannedCase>&) {}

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

CaseState case_state(const PlannedCase& planned, const CaseRecord* stored, const std::string& kind) {
  if (!stored) return CaseState::missing;
  if (stored->input_hash != planned.input_hash || stored->kind != kind) return CaseState::stale;
  return stored->status == CaseStatus::done     ? CaseState::done
         : stored->status == CaseStatus::failed ? CaseState::failed
                                                : CaseState::running;
}

bool needs_run(CaseState s, bool retry_failed) {
  return s != CaseState::done && (s != CaseState::failed || retry_failed);
}

std::vector<CaseRow> case_rows(const StudyKind& kind, const CaseStore& store) {
  std::map<std::string, CaseRecord> rows;
  for (CaseRecord& c : store.records()) rows.emplace(c.key, std::move(c));
  std::vector<CaseRow> out;
  for (const PlannedCase& c : kind.plan()) {
    CaseRow r;
    r.planned = c;
    if (auto it = rows.find(c.key); it != rows.end()) r.stored = it->second;
    r.state = case_state(c, r.stored ? &*r.stored : nullptr, kind.kind());
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<PlannedCase> pending_cases(const StudyKind& kind, const CaseStore& store, bool retry_failed) {
  struct Pending {
    PlannedCase planned;
    double cost = -1.0;  // the wall an earlier run of the case took; < 0: not known
  };
  std::vector<Pending> pending;
  std::vector<double> known;
  for (const CaseRow& r : case_rows(kind, store)) {
    if (!needs_run(r.state, retry_failed)) continue;
    Pending p{r.planned, -1.0};
    if (r.stored && r.stored->status != CaseStatus::running && r.stored->wall_seconds > 0.0 &&
        std::isfinite(r.stored->wall_seconds)) {
      p.cost = r.stored->wall_seconds;
      known.push_back(p.cost);
    }
    pending.push_back(std::move(p));
  }
  if (!known.empty()) {
    std::sort(known.begin(), known.end());
    const double median = known[known.size() / 2];
    for (Pending& p : pending)
      if (p.cost < 0.0) p.cost = median;
    std::stable_sort(pending.begin(), pending.end(), [](const Pending& a, const Pending& b) { return a.cost > b.cost; });
  }
  std::vector<PlannedCase> out;
  out.reserve(pending.size());
  for (Pending& p : pending) out.push_back(std::move(p.planned));
  return out;
}

std::size_t plan_index(const std::vector<PlannedCase>& plan, const std::string& key) {
  for (std::size_t k = 0; k < plan.size(); ++k)
    if (plan[k].key == key) return k;
  throw std::out_of_range("study: no planned case '" + key + "'");
}

std::vector<std::string> stored_results(const StudyKind& kind, const CaseStore& store, const std::string& table,
                                        std::vector<std::string>& missing) {
  std::vector<std::string> out;
  for (const CaseRow& r : case_rows(kind, store)) {
    if (r.state == CaseState::done || r.state == CaseState::failed) {
      StoreStatement q(store, "SELECT result FROM " + table + " WHERE key = ?");
      q.bind(1, r.planned.key);
      if (q.step()) {
        out.push_back(q.text(0));
        continue;
      }
    }
    missing.push_back(r.planned.key);
  }
  return out;
}

CaseRecord started_record(const StudyKind& kind, const PlannedCase& c, const std::string& worker) {
  CaseRecord r;
  r.key = c.key;
  r.kind = kind.kind();
  r.input_hash = c.input_hash;
  r.code_version = railquake_code_identity();
  r.status = CaseStatus::running;
  r.worker = worker;
  return r;
}

CaseRecord finished_record(const StudyKind& kind, const PlannedCase& c, const CaseOutcome& outcome,
                           const std::string& worker) {
  CaseRecord r = started_record(kind, c, worker);
  r.status = outcome.status;
  r.reason = outcome.reason;
  r.wall_seconds = outcome.wall_seconds;
  return r;
}

void mark_case_running(const StudyKind& kind, CaseStore& store, const PlannedCase& c, const std::string& worker) {
  store.mark_running(started_record(kind, c, worker), [&] { kind.start_rows(store, c); });
}

void commit_case(const StudyKind& kind, CaseStore& store, const PlannedCase& c, const CaseOutcome& outcome,
                 const std::string& worker) {
  store.commit(finished_record(kind, c, outcome, worker), [&] {
    if (outcome.payload.empty())
      kind.start_rows(store, c);  // the case threw: no result to write (study_kind.h)
    else
      kind.write_rows(store, c, outcome);
  });
}

CaseOutcome run_guarded_case(const StudyKind& kind, const PlannedCase& c, const CaseContext& context) {
  const auto t0 = std::chrono::steady_clock::now();
  CaseOutcome out;
  try {
    out = kind.run_case(c, context);
  } catch (const std::exception& e) {  // never lose the others: the case is failed, with why
    out = CaseOutcome{};
    out.status = CaseStatus::failed;
    out.reason = e.what();
  }
  if (out.status == CaseStatus::running) {
    out.status = CaseStatus::failed;
    out.reason = "the case ended without a result";
  }
  if (!(out.wall_seconds > 0.0)) out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

std::string encode_outcome(const std::string& key, const std::string& worker, const CaseOutcome& outcome) {
  std::string o = "outcome1 ";
  put_field(o, key);
  put_field(o, worker);
  put_field(o, static_cast<long long>(outcome.status));
  put_field(o, outcome.reason);
  put_field(o, outcome.wall_seconds);
  put_field(o, outcome.payload);
  return o;
}

SentOutcome decode_outcome(const std::string& text) {
  FieldReader r(text, "outcome text");
  if (r.word() != "outcome1") r.bad();
  SentOutcome s;
  s.key = r.str();
  s.worker = r.str();
  s.outcome.status = static_cast<CaseStatus>(r.integer_in(1, 2));  // done or failed
  s.outcome.reason = r.str();
  s.outcome.wall_seconds = r.real();
  s.outcome.payload = r.str();
  if (!r.end()) r.bad();
  return s;
}

void open_study(const StudyKind& kind, CaseStore& store) {
  store.claim_kind(kind.kind());
  kind.create_tables(store);
  store.set_meta("study", kind.name());
  store.set_meta("study_file", kind.file());
}

StudyRunSummary run_study(StudyKind& kind, CaseStore& store, const StudyRunOptions& o,
                          const std::function<void(const StudyProgress&)>& progress) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("study run: " + why);
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  open_study(kind, store);
  const std::vector<CaseRow> rows = case_rows(kind, store);
  const std::vector<PlannedCase> work = pending_cases(kind, store, o.retry_failed);
  kind.prepare(store, work);

  StudyRunSummary sum;
  sum.planned = static_cast<int>(rows.size());
  sum.reused = sum.planned - static_cast<int>(work.size());
  std::mutex lock;  // the store's one writer, and the progress report
  StudyProgress pr;
  pr.total = sum.planned;
  pr.done = sum.reused;
  pr.reused = sum.reused;
  for (const CaseRow& r : rows)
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
      const PlannedCase& c = work[i];
      const std::string name = "thread " + std::to_string(id);
      {
        std::lock_guard<std::mutex> g(lock);
        mark_case_running(kind, store, c, name);
      }
      CaseContext context;
      context.worker = name;
      if (progress) {
        context.note = [&](const std::string& line) {
          std::lock_guard<std::mutex> g(lock);
          StudyProgress p = pr;
          p.elapsed = elapsed();
          p.note = &line;
          progress(p);
        };
      }
      const CaseOutcome done = run_guarded_case(kind, c, context);
      std::lock_guard<std::mutex> g(lock);
      commit_case(kind, store, c, done, name);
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

}  // namespace railquake
