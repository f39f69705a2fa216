// The shake-table study (shake_table.h) as a study kind (study_kind.h): one case per
// (speed, frequency), its limit search run once and kept in the store, so that
// `railquake study run` gives it threads, MPI, resume after kill -9 and progress as it does
// every kind. Its table beside meta and cases (plain SQL):
//   shake_table_limits(key, speed_kmh, frequency_hz, status, limit_amplitude,
//         safe_amplitude, mode, mechanism, criterion, non_monotonic, runs, message, result)
// result: the whole limit with every run of its search as field text (base/field_text.h,
// exact doubles), from which the report writes shake_table.csv, _runs.csv and .json; the
// other columns are there to be queried.
// input_hash: the code's identity, the study file's and the vehicle file's FNV-1a 64, and
// the case's speed and frequency.
#pragma once

#include <string>
#include <vector>

#include "railquake/study/shake_table.h"
#include "railquake/study/study_kind.h"

namespace railquake {

class ShakeTableKind final : public StudyKind {
 public:
  explicit ShakeTableKind(ShakeTableStudy study);  // std::invalid_argument for an invalid study
  const ShakeTableStudy& study() const { return study_; }

  std::string kind() const override { return "shake_table"; }
  std::string name() const override { return study_.name; }
  std::string file() const override { return study_.file; }
  std::vector<PlannedCase> plan() const override;
  void create_tables(CaseStore& store) const override;
  void start_rows(CaseStore& store, const PlannedCase& c) const override;
  void write_rows(CaseStore& store, const PlannedCase& c, const CaseOutcome& outcome) const override;
  CaseOutcome run_case(const PlannedCase& c, const CaseContext& context) const override;

 private:
  struct Task {
    double speed_kmh, frequency_hz;
  };
  ShakeTableStudy study_;
  std::vector<PlannedCase> plan_;
  std::vector<Task> tasks_;
};

// "v<speed>_f<frequency>" (shortest text of each, e.g. "v270_f1.25").
std::string shake_table_case_key(double speed_kmh, double frequency_hz);

// The limits of the planned cases that the store holds with the planned hash (done or
// failed), in plan order; `missing` the keys of the others.
struct ComposedShakeTable {
  std::vector<ShakeTableLimit> limits;
  std::vector<std::string> missing;
};
ComposedShakeTable compose_shake_table(const ShakeTableKind& kind, const CaseStore& store);

// A limit with its runs as one text; decode throws std::invalid_argument on malformed text.
std::string encode_shake_table_limit(const ShakeTableLimit& l);
ShakeTableLimit decode_shake_table_limit(const std::string& text);

}  // namespace railquake
