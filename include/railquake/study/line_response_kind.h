// The line-response study (line_response.h: the structure alone under each motion, wave
// passage included) as a study kind (study_kind.h): one case per motion, so that
// `railquake study run` gives it threads, MPI, resume after kill -9 and progress. Its table
// beside meta and cases (plain SQL):
//   line_response_motions(key, pga, pgv, blocks, joints, max_displacement, max_ductility,
//         max_joint_angle, steps, termination, result)
// result: the motion's whole result (every block and joint, the run summary) as field text
// (base/field_text.h, exact doubles), from which the report writes line_response_blocks.csv,
// _joints.csv and .json. input_hash: the code's identity, the study file's and the line
// file's FNV-1a 64, the motion's entry and its files' hashes.
#pragma once

#include <string>
#include <vector>

#include "railquake/study/line_response.h"
#include "railquake/study/study_kind.h"

namespace railquake {

class LineResponseKind final : public StudyKind {
 public:
  explicit LineResponseKind(LineResponseStudy study);
  const LineResponseStudy& study() const { return study_; }

  std::string kind() const override { return "line_response"; }
  std::string name() const override { return study_.name; }
  std::string file() const override { return study_.file; }
  std::vector<PlannedCase> plan() const override;
  void create_tables(CaseStore& store) const override;
  void start_rows(CaseStore& store, const PlannedCase& c) const override;
  void write_rows(CaseStore& store, const PlannedCase& c, const CaseOutcome& outcome) const override;
  CaseOutcome run_case(const PlannedCase& c, const CaseContext& context) const override;

 private:
  LineResponseStudy study_;
  std::vector<PlannedCase> plan_;
};

// The results of the planned motions that the store holds with the planned hash, in plan
// order; `missing` the keys of the others.
struct ComposedLineResponse {
  std::vector<LineResponseResult> results;
  std::vector<std::string> missing;
};
ComposedLineResponse compose_line_response(const LineResponseKind& kind, const CaseStore& store);

std::string encode_line_response_result(const LineResponseResult& r);
LineResponseResult decode_line_response_result(const std::string& text);  // std::invalid_argument

}  // namespace railquake
