// The study kinds the command line knows: a file's `study:` value and the loader of its
// CliStudy. A new kind: its library kind (copy study/shake_table_kind.*), its loader (copy
// load_shake_table_cli_study in shake_table_command.cpp), and one line here.
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "study_command.h"
#include "railquake/io/study_file.h"

namespace railquake::cli {

namespace {

const std::vector<std::pair<std::string, std::function<CliStudy(const StudyArguments&)>>>& kinds() {
  static const std::vector<std::pair<std::string, std::function<CliStudy(const StudyArguments&)>>> table = {
      {"fragility", load_fragility_cli_study},
      {"shake_table", load_shake_table_cli_study},
      {"line_response", load_line_response_cli_study},
  };
  return table;
}

}  // namespace

CliStudy load_cli_study(const StudyArguments& args) {
  std::vector<std::string> names;
  for (const auto& k : kinds()) names.push_back(k.first);
  const std::string kind = study_kind_of(args.study, names);
  for (const auto& k : kinds())
    if (k.first == kind) return k.second(args);
  return {};  // not reached: study_kind_of accepts only the names above
}

}  // namespace railquake::cli
