#include "railquake/study/line_response_kind.h"

#include <algorithm>
#include <stdexcept>

#include "railquake/base/field_text.h"
#include "railquake/base/hash.h"
#include "railquake/study/study_engine.h"

namespace railquake {

namespace {

constexpr long long kLastBlockType = 16;  // a bound for the text's check; BlockType has fewer

}  // namespace

std::string encode_line_response_result(const LineResponseResult& r) {
  std::string o = "line1 ";
  put_field(o, r.motion);
  put_field(o, r.pga);
  put_field(o, r.pgv);
  put_run_summary(o, r.summary);
  put_field(o, static_cast<long long>(r.blocks.size()));
  for (const BlockResult& b : r.blocks) {
    put_field(o, b.id);
    put_field(o, static_cast<long long>(b.type));
    for (double x : {b.x_centre, b.kh, b.teq, b.delay, b.max_displacement, b.residual, b.ductility}) put_field(o, x);
    put_field(o, static_cast<long long>(b.ultimate_exceeded ? 1 : 0));
    put_field(o, b.max_yaw);
  }
  put_field(o, static_cast<long long>(r.joints.size()));
  for (const JointResult& j : r.joints) {
    put_field(o, j.x);
    put_field(o, j.left);
    put_field(o, j.right);
    put_field(o, j.max_angle);
  }
  put_field(o, r.wall_seconds);
  return o;
}

LineResponseResult decode_line_response_result(const std::string& text) {
  FieldReader in(text, "line-response result");
  if (in.word() != "line1") in.bad();
  LineResponseResult r;
  r.motion = in.str();
  r.pga = in.real();
  r.pgv = in.real();
  r.summary = read_run_summary(in);
  const long long nb = in.integer_in(0, 10000000);
  for (long long k = 0; k < nb; ++k) {
    BlockResult b;
    b.id = in.str();
    b.type = static_cast<BlockType>(in.integer_in(0, kLastBlockType));
    for (double* x : {&b.x_centre, &b.kh, &b.teq, &b.delay, &b.max_displacement, &b.residual, &b.ductility}) *x = in.real();
    b.ultimate_exceeded = in.integer_in(0, 1) != 0;
    b.max_yaw = in.real();
    r.blocks.push_back(std::move(b));
  }
  const long long nj = in.integer_in(0, 10000000);
  for (long long k = 0; k < nj; ++k) {
    JointResult j;
    j.x = in.real();
    j.left = in.str();
    j.right = in.str();
    j.max_angle = in.real();
    r.joints.push_back(std::move(j));
  }
  r.wall_seconds = in.real();
  if (!in.end()) in.bad();
  return r;
}

LineResponseKind::LineResponseKind(LineResponseStudy study) : study_(std::move(study)) {
  if (study_.motions.empty()) throw std::invalid_argument("line-response study: no motions");
  const std::string inputs =
      "line_response file " + hash_hex(study_.source_hash) + " line " + hash_hex(study_.line_hash);
  for (const LineResponseMotion& m : study_.motions)
    plan_.push_back({m.name, hash_hex(fnv1a64(railquake_code_identity() + "\n" + inputs + "\nmotion:" + m.input_text))});
}

std::vector<PlannedCase> LineResponseKind::plan() const { return plan_; }

void LineResponseKind::create_tables(CaseStore& store) const {
  store.exec(R"sql(
CREATE TABLE IF NOT EXISTS line_response_motions(key TEXT PRIMARY KEY, pga REAL NOT NULL, pgv REAL NOT NULL,
  blocks INTEGER NOT NULL, joints INTEGER NOT NULL, max_displacement REAL NOT NULL, max_ductility REAL NOT NULL,
  max_joint_angle REAL NOT NULL, steps INTEGER NOT NULL, termination TEXT NOT NULL, result TEXT NOT NULL);
)sql");
}

void LineResponseKind::start_rows(CaseStore& store, const PlannedCase& c) const {
  StoreStatement(store, "DELETE FROM line_response_motions WHERE key = ?").bind(1, c.key).run();
}

void LineResponseKind::write_rows(CaseStore& store, const PlannedCase& c, const CaseOutcome& outcome) const {
  start_rows(store, c);
  const LineResponseResult r = decode_line_response_result(outcome.payload);
  double d = 0, mu = 0, th = 0;
  for (const auto& b : r.blocks) {
    d = std::max(d, b.max_displacement);
    mu = std::max(mu, b.ductility);
  }
  for (const auto& j : r.joints) th = std::max(th, j.max_angle);
  StoreStatement(store,
                 "INSERT INTO line_response_motions(key, pga, pgv, blocks, joints, max_displacement, max_ductility, "
                 "max_joint_angle, steps, termination, result) VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)")
      .bind(1, c.key).bind(2, r.pga).bind(3, r.pgv).bind(4, static_cast<int>(r.blocks.size()))
      .bind(5, static_cast<int>(r.joints.size())).bind(6, d).bind(7, mu).bind(8, th)
      .bind(9, static_cast<long long>(r.summary.steps)).bind(10, to_string(r.summary.reason)).bind(11, outcome.payload).run();
}

CaseOutcome LineResponseKind::run_case(const PlannedCase& c, const CaseContext&) const {
  const std::size_t k = plan_index(plan_, c.key);
  LineResponseResult r;
  try {
    r = run_line_response_motion(study_, k);
  } catch (const std::exception& e) {  // the motion failed, with why: its row shows it (the report lists it with its message)
    r = LineResponseResult{};
    r.motion = study_.motions[k].name;
    r.summary.reason = TerminationReason::solver_failure;
    r.summary.message = e.what();
  }
  CaseOutcome out;
  out.status = r.summary.ok() ? CaseStatus::done : CaseStatus::failed;
  out.reason = r.summary.ok() ? "" : r.summary.message;
  out.wall_seconds = r.wall_seconds;
  out.payload = encode_line_response_result(r);
  return out;
}

ComposedLineResponse compose_line_response(const LineResponseKind& kind, const CaseStore& store) {
  ComposedLineResponse out;
  for (const std::string& text : stored_results(kind, store, "line_response_motions", out.missing))
    out.results.push_back(decode_line_response_result(text));
  return out;
}

}  // namespace railquake
