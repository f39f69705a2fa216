// A catalogue entry file (benchmarks/problems/<name>/problem.yaml): a problem the model file
// cannot state, built from the study's own pieces. One kind so far, the coupled sub case of
// a line (study/coupled_run.h), strict schema like every file (unknown keys rejected, one
// ModelError with file:line:column and the rule):
//
//   problem: coupled_sub_case           # required: the kind
//   name: <string>                      # required
//   description?: <string>
//   line: <path>                        # the line file (line_file.h), relative to this file
//   motion: {record: | synthesis: ...}  # motion_spec.h (acceleration drives the structure)
//   sub_case: <integer>                 # the fragility study's plan (pga_limit.h), 0-based,
//                                       # with units of the car length, as the study plans
//   cars?: 8                            # 1..16
//   speed_kmh?: 270                     # (>= 0)
//   lead_time?: 3, tail_time?: 3        # [s] the window around the dominance time (>= 0)
//   integrator?: {method?: ida | newmark, output_interval?: 0.01, ida?, newmark?}
//                                       # the integrator sections (models/README.md)
#pragma once

#include <string>

#include "railquake/integrators/integrator_choice.h"
#include "railquake/io/motion_spec.h"

namespace railquake {

struct ProblemEntry {
  std::string kind;  // "coupled_sub_case"
  std::string name, description, file;
  std::string line;  // resolved path
  MotionSpec motion;
  int sub_case = 0;
  int cars = 8;
  double speed = 75.0;  // m/s
  double lead_time = 3.0, tail_time = 3.0;
  IntegratorMethod method = IntegratorMethod::ida;
  double output_interval = 0.01;
  IdaOptions ida;          // CoupledRunOptions' defaults, then the file's
  NewmarkOptions newmark;
};

// The bytes of a file a problem opens (a model or a catalogue entry), read under every
// reader's rules: regular files only, the size limit, no NUL byte (ModelError naming the
// file and the rule).
std::string read_problem_file(const std::string& path);
// True when the YAML text has a top-level `problem:` key (a catalogue entry, not a model).
bool is_problem_entry_text(const std::string& text);
ProblemEntry parse_problem_entry(const std::string& text, const std::string& file_name_for_messages,
                                 const IdaOptions& ida_defaults, const NewmarkOptions& newmark_defaults);

}  // namespace railquake
