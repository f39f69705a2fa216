// The railquake executable, run as a user would: exit status, what goes to stdout/stderr,
// and what it writes (or, on bad input, does not write).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "railquake/io/model_file.h"
#include "railquake/io/results_writer.h"
#include "railquake/version.h"
#include "cli_support.h"

namespace railquake {
namespace {

namespace fs = std::filesystem;

using testing::CliResult;
using testing::read_file;

std::vector<std::string> read_lines(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

std::vector<double> parse_row(const std::string& line) {
  std::vector<double> values;
  std::stringstream s(line);
  for (std::string cell; std::getline(s, cell, ',');) values.push_back(std::stod(cell));
  return values;
}

class Cli : public testing::CliFixture {
 protected:
  fs::path write_model(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
};

// A mass on a spring under gravity, started from static equilibrium.
const char* const kHangingMass =
    "name: hanging mass\n"
    "dofs: [{name: m}]\n"
    "components:\n"
    "  - {type: point_mass, dof: m, mass: 2.0, gravity: 9.80665}\n"
    "  - {type: spring_damper, a: m, b: ground, stiffness: 800, damping: 1}\n"
    "integrator: {method: ida, t_end: 0.1, output_interval: 0.01}\n"
    "static_start: true\n";

// The libsundials_ida this test process has mapped (/proc/self/maps), symlinks resolved:
// the CLI is linked with the same RPATH, so it must name the same file.
std::string mapped_sundials_ida() {
  std::ifstream maps("/proc/self/maps");
  for (std::string line; std::getline(maps, line);) {
    const auto slash = line.find('/');
    if (slash == std::string::npos || line.find("libsundials_ida.so") == std::string::npos) continue;
    return fs::canonical(line.substr(slash)).string();
  }
  return "";
}

TEST_F(Cli, VersionExitsZeroAndNamesTheSundialsLibraryActuallyLoaded) {
  const CliResult r = run("--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.err, "");
  const std::string lib = mapped_sundials_ida();
  ASSERT_FALSE(lib.empty()) << "libsundials_ida is not mapped into the test process";
  EXPECT_NE(r.out.find("SUNDIALS 6.4.1 "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(lib), std::string::npos) << r.out << " should name " << lib;
  // "optimised" exactly when scripts/build-sundials' stamp is in the library's prefix.
  const bool stamped = fs::exists(fs::path(lib).parent_path().parent_path() / ".railquake-built");
  EXPECT_EQ(r.out.find("NOT optimised") == std::string::npos, stamped) << r.out;
  EXPECT_EQ(r.out.find("railquake " + std::string(kVersion) + "\n"), 0u) << r.out;
}

TEST_F(Cli, BadModelExitsTwoWithTheMessageAndWritesNothing) {
  std::string text = kHangingMass;
  text.replace(text.find("mass: 2.0"), 9, "mass: -2");
  const fs::path model = write_model("bad.yaml", text);
  const fs::path out = dir_ / "out";
  const CliResult r = run("run '" + model.string() + "' --out '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, model.string() +
                       ":4:38: error: 'mass' in point_mass (components[0]) must be > 0, got -2 "
                       "[positive]\n");
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(Cli, MalformedAndMissingFilesExitTwo) {
  const fs::path model = write_model("cut.yaml", "name: x\ncomponents:\n  - {type: point_mass");
  CliResult r = run("run '" + model.string() + "' --out '" + (dir_ / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, model.string() +
                       ":3:1: error: YAML syntax: end of map flow not found [yaml-syntax]\n");
  EXPECT_FALSE(fs::exists(dir_ / "out"));

  r = run("run '" + (dir_ / "none.yaml").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, (dir_ / "none.yaml").string() +
                       ": error: cannot read the model file: no such file [file-not-readable]\n");
}

TEST_F(Cli, UsageErrorsExitTwo) {
  const fs::path model = write_model("m.yaml", kHangingMass);
  EXPECT_EQ(run("").exit_code, 2);
  EXPECT_EQ(run("frobnicate").exit_code, 2);
  EXPECT_EQ(run("run").exit_code, 2);
  EXPECT_EQ(run("run '" + model.string() + "' --bogus").exit_code, 2);
  CliResult r = run("run '" + model.string() + "' --integrator rk4");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--integrator: rk4 not in {ida,newmark}"), std::string::npos) << r.err;
  r = run("run '" + model.string() + "' --t-end -1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--t-end: must be a finite number > 0 (seconds), got '-1'"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(run("run '" + model.string() + "' --t-end nan").exit_code, 2);
}

TEST_F(Cli, OutputPathThatIsAFileExitsTwo) {
  const fs::path model = write_model("m.yaml", kHangingMass);
  const fs::path blocker = write_model("blocker", "not a directory\n");
  const CliResult r = run("run '" + model.string() + "' --out '" + blocker.string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("railquake: error: cannot create the output directory '" +
                            blocker.string() + "'",
                        0),
            0u)
      << r.err;
}

TEST_F(Cli, RunWritesHistoryAndSummary) {
  const fs::path model = write_model("m.yaml", kHangingMass);
  const fs::path out = dir_ / "results" / "nested";
  const CliResult r = run("run '" + model.string() + "' --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("ida: completed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("kinsol"), std::string::npos) << r.out;  // the static start ran

  const auto lines = read_lines(out / "history.csv");
  ASSERT_EQ(lines.size(), 1u + 11u);  // header + t = 0, 0.01, ..., 0.1
  EXPECT_EQ(lines[0], "t,m.q,m.v");
  const auto first = parse_row(lines[1]);
  ASSERT_EQ(first.size(), 3u);
  EXPECT_EQ(first[0], 0.0);
  // Static start: hanging at -m g / k, at rest, and it stays there.
  EXPECT_NEAR(first[1], -2.0 * 9.80665 / 800.0, 1e-10);
  EXPECT_NEAR(first[2], 0.0, 1e-12);
  const auto last = parse_row(lines.back());
  EXPECT_NEAR(last[0], 0.1, 1e-12);
  EXPECT_NEAR(last[1], -2.0 * 9.80665 / 800.0, 1e-7);

  const std::string summary = read_file(out / "summary.json");
  char hash[40];
  std::snprintf(hash, sizeof hash, "fnv1a64:%016llx",
                static_cast<unsigned long long>(fnv1a64(read_file(model))));
  EXPECT_NE(summary.find(std::string("\"source_hash\": \"") + hash + "\""), std::string::npos)
      << summary;
  EXPECT_NE(summary.find("\"name\": \"hanging mass\""), std::string::npos);
  EXPECT_NE(summary.find("\"integrator\": \"ida\""), std::string::npos);
  EXPECT_NE(summary.find(std::string("\"railquake_version\": \"") + kVersion + "\""),
            std::string::npos);
  EXPECT_NE(summary.find("\"termination\":\"completed\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"static_equilibrium\": {"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"rows\": 11"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"max_abs_displacement\": {\"m\": 0.0245"), std::string::npos)
      << summary;
}

TEST_F(Cli, ShippedModelRunsWithBothIntegratorsAndTheyAgree) {
  const std::string model = std::string(RAILQUAKE_SOURCE_DIR) + "/models/verification.yaml";
  std::vector<std::vector<std::vector<double>>> histories;
  for (const char* integrator : {"ida", "newmark"}) {
    const fs::path out = dir_ / integrator;
    const CliResult r = run("run '" + model + "' --integrator " + integrator +
                            " --t-end 0.05 --out '" + out.string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    const auto lines = read_lines(out / "history.csv");
    ASSERT_EQ(lines.size(), 1u + 51u);
    EXPECT_EQ(lines[0], "t,rider.q,rider.v,rail.w16.q,rail.w16.v,rail.r0.q,rail.r0.v,drop.q,drop.v");
    EXPECT_NE(read_file(out / "summary.json").find(std::string("\"integrator\": \"") +
                                                   integrator + "\""),
              std::string::npos);
    histories.emplace_back();
    for (std::size_t i = 1; i < lines.size(); ++i) histories.back().push_back(parse_row(lines[i]));
  }
  // Same assembled model, two integrators: the displacement histories agree to 0.5 % of
  // each one's peak (measured: <= 0.19 %, the midspan and end rotation of the bare rail,
  // whose high modes Newmark's fixed 1e-4 s step treats differently). Velocities of the rail
  // are not compared: IDA's error test here covers displacements only.
  const auto& ida = histories[0];
  const auto& newmark = histories[1];
  for (int col : {1, 3, 5, 7}) {
    double peak = 0.0, worst = 0.0;
    for (std::size_t i = 0; i < ida.size(); ++i) {
      ASSERT_EQ(ida[i][0], newmark[i][0]);
      peak = std::max(peak, std::abs(ida[i][col]));
      worst = std::max(worst, std::abs(ida[i][col] - newmark[i][col]));
    }
    EXPECT_LE(worst, 5e-3 * peak) << "column " << col;
  }
  // The drop mass falls freely until 0.032 s: -g t^2 / 2 exactly (row of t = 0.02).
  for (const auto& h : histories) EXPECT_NEAR(h[20][7], -0.5 * 9.80665 * 0.02 * 0.02, 1e-8);
}

TEST_F(Cli, SolverFailureExitsOneAndStillWritesTheSummary) {
  std::string text = kHangingMass;
  text.replace(text.find("output_interval: 0.01}"), 22,
               "output_interval: 0.01, ida: {max_steps: 3}}");
  const fs::path model = write_model("m.yaml", text);
  const fs::path out = dir_ / "out";
  const CliResult r = run("run '" + model.string() + "' --out '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("railquake: error: ida run failed (solver_failure)"), std::string::npos)
      << r.err;
  EXPECT_NE(read_file(out / "summary.json").find("\"termination\":\"solver_failure\""),
            std::string::npos);
}

// The results writer on its own: decimation to the recording interval, the maxima, JSON
// escaping, and a write failure reported rather than lost.
class CliResultsWriter : public Cli {
 protected:
  static Model two_dof_model(const std::string& outputs) {
    return parse_model(
        "name: \"quote\\\" and\\ttab\"\n"
        "dofs: [{name: a}, {name: b}]\n"
        "components:\n"
        "  - {type: point_mass, dof: a, mass: 1}\n"
        "  - {type: point_mass, dof: b, mass: 1}\n"
        "  - {type: spring_damper, a: a, b: b, stiffness: 1}\n"
        "integrator: {t_end: 1, output_interval: 0.01}\n" + outputs,
        "w.yaml");
  }
};

TEST_F(CliResultsWriter, DecimatesAndTracksMaxima) {
  const Model model = two_dof_model("outputs: {dofs: [b], interval: 0.02}\n");
  ResultsWriter writer(model, dir_ / "out");
  // y = [q_a, q_b, v_a, v_b]; feed the integrator's 0.01 grid, computed as i * h.
  for (int i = 0; i <= 10; ++i) {
    const double t = i * 0.01;
    const std::vector<double> y = {100.0, -t, 7.0, (i == 3 ? -9.0 : 0.5)}, yp(4, 0.0);
    ASSERT_TRUE(writer.on_output(t, y, yp));
  }
  RunSummary run;
  run.integrator = "ida";
  run.reason = TerminationReason::completed;
  writer.finish(run, nullptr);
  const auto lines = read_lines(dir_ / "out" / "history.csv");
  ASSERT_EQ(lines.size(), 1u + 6u);  // t = 0, 0.02, ..., 0.1
  EXPECT_EQ(lines[0], "t,b.q,b.v");
  EXPECT_EQ(lines[2], "0.02,-0.02,0.5");
  EXPECT_EQ(writer.rows(), 6);
  // |q_b| peaks at t = 0.1; v_b = -9 only at the skipped t = 0.03 (not recorded).
  EXPECT_DOUBLE_EQ(writer.max_abs_displacement()[0], 0.1);
  EXPECT_DOUBLE_EQ(writer.max_abs_velocity()[0], 0.5);
  const std::string summary = read_file(dir_ / "out" / "summary.json");
  EXPECT_NE(summary.find("\"name\": \"quote\\\" and\\ttab\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"max_abs_displacement\": {\"b\": 0.10000000000000001}"),
            std::string::npos)
      << summary;
  EXPECT_NE(summary.find("\"static_equilibrium\": null"), std::string::npos);
}

TEST_F(CliResultsWriter, WriteFailureIsReportedAndLeavesNoFile) {
  const Model model = two_dof_model("");
  fs::create_directories(dir_ / "full");
  // Every write to /dev/full fails with ENOSPC: the error must surface from finish(), and
  // neither history.csv nor summary.json may appear (results whole or not at all).
  const fs::path partial = dir_ / "full" / "history.csv.partial";
  fs::create_symlink("/dev/full", partial);
  {
    ResultsWriter writer(model, dir_ / "full");
    const std::vector<double> y(4, 0.0), yp(4, 0.0);
    for (int i = 0; i < 2000; ++i) {
      if (!writer.on_output(i * 0.01, y, yp)) break;  // may fail once the buffer flushes
    }
    RunSummary run;
    try {
      writer.finish(run, nullptr);
      FAIL() << "no ResultsError";
    } catch (const ResultsError& e) {
      EXPECT_EQ(std::string(e.what()), "cannot write '" + partial.string() + "': No space left on device");
    }
  }
  EXPECT_FALSE(fs::exists(dir_ / "full" / "history.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "full" / "summary.json"));
  EXPECT_FALSE(fs::is_symlink(partial)) << "the partial file is removed";
}

TEST_F(CliResultsWriter, AnAbandonedRunLeavesNothingAndAFinishedOneNoPartialFile) {
  const Model model = two_dof_model("");
  const std::vector<double> y(4, 0.0), yp(4, 0.0);
  {
    ResultsWriter writer(model, dir_ / "abandoned");
    writer.on_output(0.0, y, yp);
    EXPECT_TRUE(fs::exists(dir_ / "abandoned" / "history.csv.partial"));
  }  // destroyed without finish(): a run that threw
  EXPECT_TRUE(fs::is_empty(dir_ / "abandoned"));
  {
    ResultsWriter writer(model, dir_ / "done");
    writer.on_output(0.0, y, yp);
    writer.finish(RunSummary{}, nullptr);
  }
  EXPECT_TRUE(fs::exists(dir_ / "done" / "history.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "done" / "summary.json"));
  EXPECT_FALSE(fs::exists(dir_ / "done" / "history.csv.partial"));
  EXPECT_FALSE(fs::exists(dir_ / "done" / "summary.json.partial"));
}

}  // namespace
}  // namespace railquake
