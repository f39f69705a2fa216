// The line-response study (issue 5, studies/line_response.yaml): the structure of a whole
// line alone (no train) under one or more ground motions at one PGA, with wave passage:
// per block the maximum lateral displacement relative to its ground, the residual
// displacement, the ductility and the maximum yaw; per joint the maximum kink angle between
// the decks meeting there (paper Fig. 10, its structure rows). Each motion is one IDA run
// of the whole line (about 2 DOFs per block); the study engine runs the motions as the
// cases of the line_response kind (line_response_kind.h), in parallel, and the results do
// not depend on the number of threads.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "railquake/integrators/ida.h"
#include "railquake/io/motion_spec.h"
#include "railquake/structure/line.h"
#include "railquake/structure/viaduct.h"

namespace railquake {

struct LineResponseMotion {
  std::string name;
  MotionSpec spec;  // its pga_gal scales it
  std::string input_text;  // its entry in the file and its files' FNV-1a 64 (the case's hash)
};

struct LineResponseStudy {
  std::string name = "line_response";
  std::string file;
  std::uint64_t source_hash = 0;
  std::string line_file;
  std::uint64_t line_hash = 0;  // FNV-1a 64 of the line file's bytes
  Line line;
  std::vector<LineResponseMotion> motions;
  ViaductOptions structure;
  IdaOptions ida;  // t_end: the motion's duration unless set (> 0) by the file
  double t_end = 0.0;
};

struct BlockResult {
  std::string id;
  BlockType type = BlockType::rigid_frame;
  double x_centre = 0.0, kh = 0.0, teq = 0.0, delay = 0.0;
  double max_displacement = 0.0;  // |y - y_g| max, m
  double residual = 0.0;          // y - y_g at the end, m
  double ductility = 0.0;
  bool ultimate_exceeded = false;
  double max_yaw = 0.0;           // rad
};

struct JointResult {
  double x = 0.0;
  std::string left, right;
  double max_angle = 0.0;  // rad
};

struct LineResponseResult {
  std::string motion;
  double pga = 0.0, pgv = 0.0;  // of the motion used (m/s^2, m/s)
  RunSummary summary;
  std::vector<BlockResult> blocks;  // blocks with DOFs only
  std::vector<JointResult> joints;
  double wall_seconds = 0.0;
};

LineResponseResult run_line_response_motion(const LineResponseStudy& study, std::size_t motion);

// Strict YAML (models/README.md conventions), paths relative to the file:
//   study: line_response
//   name: <string>?
//   line: <line CSV>
//   motions: [{name: <string>, record: ... | synthesis: ..., seed: ..., pga_gal: ..., ...}]
//   structure: {law?: trilinear|linear, yaw?: bool, unloading_exponent?, ultimate_ductility?,
//               deck_width?}
//   wave: {vs?: 400, incidence_deg?: 30, direction?: with_train|against_train|none}
//   ida: {rtol?, atol?, max_order?, max_step?, max_steps?}
//   t_end: <s>?
LineResponseStudy load_line_response_study(const std::string& path);
LineResponseStudy parse_line_response_study(const std::string& text, const std::string& file);

std::string line_response_blocks_csv(const std::vector<LineResponseResult>& results);
std::string line_response_joints_csv(const std::vector<LineResponseResult>& results);
std::string line_response_json(const LineResponseStudy& study,
                               const std::vector<LineResponseResult>& results);

}  // namespace railquake
