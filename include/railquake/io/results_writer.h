// Writes a run's results: an Observer that streams the model's output DOFs (displacement
// q and velocity v) at the recording times to <out>/history.csv, and at the end
// <out>/summary.json (what was run, with which code, and how it went: the reproducibility
// record of a run).
//
// history.csv: header "t,<dof>.q,<dof>.v,..." (outputs' order), then the extra columns'
//   names if any (HistoryColumns: e.g. "<wheel>.lateral,<wheel>.rise"), one row per
//   recorded time, numbers as %.17g (round-trip exact).
// summary.json: {"model": {name, file, source_hash}, "integrator", "railquake_version",
//   "sundials_build", "static_equilibrium": RunSummary or null, "run": RunSummary,
//   "outputs": {interval, rows, history, max_abs_displacement: {dof: max |q|},
//   max_abs_velocity: {dof: max |v|}}, then each section added by add_summary_section
//   (e.g. "train": ..., train_results.h)}.
//
// Rows are written through a stdio buffer with a fixed-size format buffer: recording does
// not allocate inside the integrator's step loop.
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "railquake/integrators/observer.h"
#include "railquake/integrators/run_summary.h"
#include "railquake/io/model_file.h"

namespace railquake {

// A results file could not be created or written; what() names the path and the reason.
class ResultsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Columns of history.csv computed from the state rather than read from it (quantities that
// are not DOFs, e.g. a wheel's displacement relative to its rail). values() is called at
// every recorded row and must not allocate.
class HistoryColumns {
 public:
  virtual ~HistoryColumns() = default;
  virtual const std::vector<std::string>& names() const = 0;
  // Writes names().size() values into `out`.
  virtual void values(double t, std::span<const double> y, std::span<const double> yp,
                      std::span<double> out) = 0;
};

class ResultsWriter final : public Observer {
 public:
  // Creates `directory` (with its parents) and history.csv with its header. The model's
  // output DOFs must exist in its system. ResultsError when any of it fails. `extra`
  // (may be null) adds its columns after the DOFs'.
  ResultsWriter(const Model& model, std::filesystem::path directory,
                std::shared_ptr<HistoryColumns> extra = nullptr);
  ~ResultsWriter() override;
  ResultsWriter(const ResultsWriter&) = delete;
  ResultsWriter& operator=(const ResultsWriter&) = delete;

  // Records a row at t_first, t_first + interval, ... (the model's outputs.interval, a
  // multiple of the integrator's grid). Returns false, which stops the run, when a write
  // fails; finish() then reports it.
  bool on_output(double t, std::span<const double> y, std::span<const double> yp) override;

  // Closes history.csv and writes summary.json. `static_summary` may be null (no static
  // start). ResultsError on any write failure, including one met during the run.
  void finish(const RunSummary& run, const RunSummary* static_summary);

  // Adds `"key": json` to summary.json after "outputs"; `json` is one JSON value. A key
  // added twice keeps the last value.
  void add_summary_section(const std::string& key, std::string json);

  const std::filesystem::path& directory() const { return directory_; }
  std::filesystem::path history_path() const { return directory_ / "history.csv"; }
  std::filesystem::path summary_path() const { return directory_ / "summary.json"; }
  // Both files are written beside their final names with this suffix and renamed into
  // place by finish() once whole; a run that throws or is abandoned leaves neither.
  static constexpr const char* kPartialSuffix = ".partial";
  std::int64_t rows() const { return rows_; }
  // Per output DOF (outputs' order), over the recorded rows.
  const std::vector<double>& max_abs_displacement() const { return max_abs_q_; }
  const std::vector<double>& max_abs_velocity() const { return max_abs_v_; }

 private:
  bool fail_write(const std::string& what);
  static std::filesystem::path partial(const std::filesystem::path& p) {
    std::filesystem::path t = p;
    t += kPartialSuffix;
    return t;
  }

  std::filesystem::path directory_;
  std::string model_name_, model_file_, integrator_;
  std::uint64_t source_hash_ = 0;
  std::vector<std::string> names_;
  std::vector<int> q_index_, v_index_;  // positions in y
  int state_size_min_ = 0;              // y must hold at least [q, v]
  double interval_ = 0.0;
  bool first_ = true;
  double t_first_ = 0.0;
  std::int64_t next_k_ = 0;  // next recording time is t_first + next_k * interval
  std::FILE* history_ = nullptr;
  std::string write_error_;
  std::int64_t rows_ = 0;
  std::vector<double> max_abs_q_, max_abs_v_;
  std::shared_ptr<HistoryColumns> extra_;
  std::vector<double> extra_values_;
  std::vector<std::pair<std::string, std::string>> sections_;
};

// JSON string literal (quotes and escapes), and a number (%.17g, or the digits asked for;
// null when not finite, which JSON cannot hold).
std::string json_string(const std::string& s);
std::string json_number(double x, int significant_digits = 17);
// "[lo, hi]", or null for an interval not computed (both ends 0) or not finite.
std::string json_interval(double lo, double hi, int significant_digits = 17);

}  // namespace railquake
