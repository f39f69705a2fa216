// The fragility study kind's part of the store (case_store.h holds the part every kind
// shares). A case is one (variant, motion, sub case) of a fragility study: the PGA_L search of
// the sub case's evaluation units (study/pga_limit.h). Its tables beside meta and cases
// (plain SQL: query them with the sqlite3 shell):
//   motions(name, input_hash, pga, pgv, dominance_time)   the base motions (m/s^2, m/s, s)
//   fragility_cases(key, variant, motion, sub_case, seed, units, derailed_units,
//         deviated_units, failed_units, runs, dofs)      the case's inputs and counts
//   units(case_key, unit, x_centre, pga_derailment, pga_deviation, safe_derailment, mode,
//         max_surface_force, failed)      per evaluation unit; NULL limit = none up to pga_max
//   runs(case_key, seq, pga, ok, stopped_early, steps, derailed, deviated, integrator,
//        message, ida_failure, wall_s)    every coupled run of the search, in order
// A failed case (a run it needed failed, or the case threw: `reason` says why) keeps the
// limits of the units that did not need the failed run.
//
// input_hash: FNV-1a 64 of the code's identity (version and git commit) and the text of
// everything the case depends on (study/fragility_study.h input_text of the study, the
// variant and the motion, the sub case index). A stored case is reused only when its hash
// equals the planned one; a changed model, motion or code makes it stale, and it is run again.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "railquake/base/hash.h"
#include "railquake/study/case_store.h"
#include "railquake/study/pga_limit.h"

namespace railquake {

struct StoredCase {
  std::string key;  // "<variant>/<motion>/<sub case>", "<motion>/<sub case>" for the base model
  std::string variant, motion;
  int sub_case = 0;
  std::string input_hash;    // 16 hex digits
  std::string code_version;  // railquake_code_identity() of the code that ran it
  std::uint64_t seed = 0;    // the motion's synthesis seed (0 for a record)
  CaseStatus status = CaseStatus::running;
  std::string reason;        // why failed
  SubCaseResult result;      // result.sub_case: only its index is stored
  double wall_seconds = 0.0;
  std::string started_at, finished_at;  // UTC, ISO 8601
  std::string worker;        // "thread 2", "rank 3 host"
};

struct StoredMotion {
  std::string name, input_hash;
  double pga = 0.0, pgv = 0.0, dominance_time = 0.0;
};

std::string case_key(const std::string& variant, const std::string& motion, int sub_case);

// The kind's tables (CREATE TABLE IF NOT EXISTS) and its rows, on any store.
void create_fragility_tables(CaseStore& store);
void put_motion(CaseStore& store, const StoredMotion& m);
std::optional<StoredMotion> stored_motion(const CaseStore& store, const std::string& name);
// The case's row and its units and runs; nullopt when absent.
std::optional<StoredCase> find_fragility_case(const CaseStore& store, const std::string& key);
// Status and hash of every case (no units or runs), ordered by key.
std::vector<StoredCase> list_fragility_cases(const CaseStore& store);
// Inside a transaction: the key's fragility rows replaced by the case's (a running case:
// its fragility_cases row with zero counts, no units or runs).
void write_fragility_rows(CaseStore& store, const StoredCase& c);
// The case's row in the shared cases table.
CaseRecord record_of(const StoredCase& c);
// motions, fragility_cases, units and runs as text (dump_cases' conventions).
std::string dump_fragility_tables(const CaseStore& store, bool with_timings);

// A store opened for a fragility study: the shared store with the kind's tables (made unless
// read-only), and the kind's rows as members.
class FragilityStore : public CaseStore {
 public:
  explicit FragilityStore(const std::string& path, Mode mode = Mode::read_write);

  void put_motion(const StoredMotion& m) { railquake::put_motion(*this, m); }
  std::optional<StoredMotion> motion(const std::string& name) const { return stored_motion(*this, name); }
  std::optional<StoredCase> find(const std::string& key) const { return find_fragility_case(*this, key); }
  std::vector<StoredCase> list() const { return list_fragility_cases(*this); }
  // Marks a case running (replaces whatever was stored under its key), committed.
  void mark_running(const StoredCase& c);
  // Writes the finished case (status done or failed) with its units and runs, in one
  // transaction that replaces the key's earlier rows.
  void commit(const StoredCase& c);
  // Every table as text, rows ordered by key (dump_cases, then the kind's tables).
  std::string dump(bool with_timings) const;
};
// The store's name before the engine served other kinds.
using StudyStore = FragilityStore;

// A finished case as one self-delimiting text (exact doubles): what an MPI worker sends to
// the writer. decode throws std::invalid_argument on malformed text.
std::string encode_case(const StoredCase& c);
StoredCase decode_case(const std::string& text);

}  // namespace railquake
