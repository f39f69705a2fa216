// The readers that take a user's file, one entry each, for the libFuzzer harness
// (tests/fuzz/fuzz_reader.cpp, one binary per target) and for the regression test that
// replays every saved input under the normal build (tests/fuzz_regression_test.cpp).
// The contract under test: any bytes give either a parsed value or a ModelError /
// std::invalid_argument with a message. Anything else (another exception, a crash, a
// sanitizer report, a hang) is a bug.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

#include "railquake/analysis/fragility.h"
#include "railquake/analysis/risk.h"
#include "railquake/io/line_file.h"
#include "railquake/io/model_file.h"
#include "railquake/io/problem_entry_file.h"
#include "railquake/io/record_reader.h"
#include "railquake/io/synthesis_file.h"
#include "railquake/io/vehicle_file.h"
#include "railquake/study/fragility_study.h"
#include "railquake/study/shake_table_file.h"
#include "railquake/io/risk_file.h"
#include "railquake/io/fragility_counts_file.h"

namespace railquake::fuzz {

// Target names, as the harness binaries and the regression folders are called.
inline constexpr const char* kTargets[] = {"at2",     "knet",   "two_column", "model", "vehicle", "line",
                                           "study",   "hazard", "counts",     "synthesis", "shake_table"};

// Parses `text` with the reader `target`; true when it parsed, false when it refused with
// the documented error. Other exceptions propagate.
inline bool parse(std::string_view target, const std::string& text) {
  const std::string file = "fuzz-input";
  try {
    if (target == "at2") {
      parse_record(text, file, {RecordFormat::at2, std::nullopt});
    } else if (target == "knet") {
      parse_record(text, file, {RecordFormat::knet, std::nullopt});
    } else if (target == "two_column") {
      parse_record(text, file, {RecordFormat::two_column, std::nullopt});  // the unit from the header
    } else if (target == "model") {
      // As Problem::open reads a file: a catalogue entry (a top-level `problem:`) or a model.
      if (is_problem_entry_text(text)) {
        parse_problem_entry(text, file, IdaOptions{}, NewmarkOptions{});
      } else {
        parse_model(text, file);
      }
    } else if (target == "vehicle") {
      parse_vehicle(text, file);
    } else if (target == "line") {
      parse_line(text, file);
    } else if (target == "study") {
      parse_fragility_study(text, file);
    } else if (target == "hazard") {
      parse_hazard_curve(text, file);
    } else if (target == "counts") {
      parse_fragility_counts(text, file);
    } else if (target == "synthesis") {
      parse_synthesis_file(text, file);
    } else if (target == "shake_table") {
      parse_shake_table_study(text, file);
    } else {
      throw std::logic_error("fuzz: unknown target " + std::string(target));
    }
    return true;
  } catch (const ModelError&) {
    return false;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

}  // namespace railquake::fuzz
