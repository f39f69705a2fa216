// The bad-input table (issue 16): the CLI run on each probe of the hard probe, as
// a user would. Three things are checked on every row: the exit code (2 for bad input), one
// message on stderr that names the file and, where the input is a text file, the line and
// column of what is wrong (never 1:1 for a value deeper in the file), and that nothing was
// written (the --out folder does not exist afterwards). Every command runs under
// `timeout 60`, so a hang fails the row (exit 124) instead of stalling the suite.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "cli_support.h"

namespace railquake {
namespace {

namespace fs = std::filesystem;
using testing::CliFixture;
using testing::CliResult;

const std::string kSource = RAILQUAKE_SOURCE_DIR;

struct Probe {
  std::string name;
  std::vector<std::pair<std::string, std::string>> files;  // written into the scratch folder
  std::string args;     // "{d}" is the scratch folder
  int exit_code;
  std::string pattern;  // ECMAScript regex searched in stderr ("{d}" substituted)
};

std::string study(const std::string& motions_extra, const std::string& extra) {
  return "study: fragility\nname: probe\nline: " + kSource + "/models/line_6300.csv\nmotions:\n"
         "  - {name: II, synthesis: " + kSource + "/models/motions/l2_spectrum_II_g2.yaml, seed: 1" +
         motions_extra + "}\ntrain: {cars: 8}\nsearch: {pga_min_gal: 100, pga_max_gal: 1000, step_gal: 100}\n" + extra;
}

std::string shake_table(const std::string& speeds, const std::string& search) {
  return "study: shake_table\nvehicle: " + kSource + "/models/vehicle_shinkansen.yaml\nspeeds_kmh: " + speeds +
         "\nfrequencies_hz: [1.0]\nsearch:\n  amplitude_max: 0.2\n" + search;
}

const std::string kCounts = "im,n,failures\n1.0,10,1\n2.0,10,5\n3.0,10,9\n";
const std::string kRecord = kSource + "/tests/data/records/elcentro_1940_ns_rsn6.AT2";

std::vector<Probe> probes() {
  std::string nul = kCounts;
  nul.insert(nul.find("2.0") + 2, 1, '\0');
  return {
      {"a named pipe as the counts", {}, "fit {d}/pipe.csv --out {d}/out", 2, "pipe\\.csv.*not a regular file"},
      {"/dev/zero as a record", {}, "motion info /dev/zero --out {d}/out", 2, "/dev/zero.*not a regular file"},
      {"a symlink loop", {}, "fit {d}/loop_a.csv --out {d}/out", 2, "loop_a\\.csv.*symbolic links"},
      {"a NUL byte in the counts", {{"nul.csv", nul}}, "fit {d}/nul.csv --out {d}/out", 2,
       "nul\\.csv:3:3: .*NUL byte"},
      {"perfectly separated counts", {{"sep.csv", "im,n,failures\n1,10,0\n2,10,0\n3,10,10\n4,10,10\n"}},
       "fit {d}/sep.csv --out {d}/out", 2, "perfectly separated"},
      {"a negative seed", {{"c.csv", kCounts}}, "fit {d}/c.csv --seed -1 --out {d}/out", 2,
       "--seed: must be a whole number"},
      {"a 20-digit seed", {{"c.csv", kCounts}}, "fit {d}/c.csv --seed 99999999999999999999 --out {d}/out", 2,
       "--seed: must be a whole number"},
      {"a NaN PGA", {}, "coupled " + kSource + "/studies/fragility.yaml --pga-gal nan --out {d}/out", 2,
       "--pga-gal: must be a finite number > 0 \\(gal\\), got 'nan'"},
      {"a negative PGA, with a short range", {}, "coupled " + kSource + "/studies/fragility.yaml --pga-gal -1 --out {d}/out",
       2, "--pga-gal: must be a finite number > 0 \\(gal\\), got '-1'\\n"},
      {"a NaN damping", {}, "motion spectrum " + kRecord + " --damping nan --out {d}/out", 2,
       "--damping: must be a finite number in \\[0, 0.99\\]"},
      {"an AT2 header claiming 4e9 points", {{"big.AT2", "PEER\nheader\nACCELERATION IN G\nNPTS= 4000000000, DT= .0100 SEC\n0.1 0.2\n"}},
       "motion info {d}/big.AT2 --out {d}/out", 2, "big\\.AT2:4:\\d+: .*NPTS = 4000000000 is more than"},
      {"an AT2 step of 1e-300 s", {{"dt.AT2", "PEER\nheader\nACCELERATION IN G\nNPTS= 3, DT= 1e-300 SEC\n0.1 0.2 0.1\n"}},
       "motion info {d}/dt.AT2 --out {d}/out", 2, "dt\\.AT2:4:\\d+: .*DT must be between 1e-6 and 10 seconds"},
      {"YAML nested 3000 deep", {{"deep.yaml", "name: x\ndofs: " + std::string(3000, '[') + std::string(3000, ']') + "\n"}},
       "run {d}/deep.yaml --out {d}/out", 2, "deep\\.yaml:2:\\d+: error: YAML syntax: nested \\d+ levels deep, past the parser's limit"},
      {"a sub case given twice on the command line", {}, "study plan " + kSource + "/studies/quick.yaml --sub-cases 8 8", 2,
       "--sub-cases: sub case 8 is listed twice"},
      {"a sub case listed twice", {{"s.yaml", study("", "sub_cases: [8, 8]\n")}}, "study plan {d}/s.yaml", 2,
       "s\\.yaml:8:\\d+: error: sub case 8 is listed twice"},
      {"an empty sub case list", {{"s.yaml", study("", "sub_cases: []\n")}}, "study plan {d}/s.yaml", 2,
       "s\\.yaml:8:\\d+: .*empty list"},
      {"a sub case out of range", {{"s.yaml", study("", "sub_cases: [999]\n")}}, "study plan {d}/s.yaml", 2,
       "s\\.yaml:8:\\d+: error: sub case 999 is not in 0\\.\\."},
      {"a motion name with a comma", {{"s.yaml", std::regex_replace(study("", ""), std::regex("name: II"), "name: \"a,b\"")}},
       "study plan {d}/s.yaml", 2, "s\\.yaml:5:\\d+: .*motion name 'a,b'"},
      {"an unknown key inside a motion", {{"s.yaml", study(", colour: red", "")}}, "study plan {d}/s.yaml", 2,
       "s\\.yaml:5:\\d+: error: unknown key 'colour'"},
      {"a lead time of 1e300 s", {{"s.yaml", study("", "run: {lead_s: 1.0e300}\n")}}, "study plan {d}/s.yaml", 2,
       "s\\.yaml:8:\\d+: .*lead_s must be at most 3600"},
      // The run: section's ida: / newmark: (issue 17: the one reader of every file kind).
      {"rtol given twice in run:", {{"s.yaml", study("", "run: {rtol: 1.0e-4, ida: {rtol: 1.0e-5}}\n")}},
       "study plan {d}/s.yaml", 2, "s\\.yaml:8:\\d+: error: rtol and ida\\.rtol say the same: give one \\[duplicate\\]"},
      {"an unknown key in run.ida", {{"s.yaml", study("", "run: {ida: {rtol: 1.0e-4, colour: red}}\n")}},
       "study plan {d}/s.yaml", 2, "s\\.yaml:8:\\d+: error: unknown key 'colour'"},
      {"a negative Newmark step in run.newmark", {{"s.yaml", study("", "run: {newmark: {step: -1.0e-4}}\n")}},
       "study plan {d}/s.yaml", 2, "s\\.yaml:8:\\d+: .*step.*\\[positive\\]"},
      {"a shake-table resolution of 1e-300", {{"t.yaml", shake_table("[0]", "  resolution: 1.0e-300\n")}},
       "shake-table {d}/t.yaml --out {d}/out", 2, "t\\.yaml:7:\\d+: .*resolution must be at least"},
      {"a shake-table speed of 1e300 km/h", {{"t.yaml", shake_table("[1.0e300]", "")}},
       "shake-table {d}/t.yaml --out {d}/out", 2, "t\\.yaml:3:\\d+: .*1000 km/h"},
      {"a seismic coefficient of 1e200", {}, "section --line " + kSource +
       "/models/line_6300.csv --from 1000 --to 1100 --seismic-coefficient 1e200", 2,
       "--seismic-coefficient: must be a finite number in \\[-10, 10\\]"},
      {"a gravity of 1e300 with a static start",
       {{"g.yaml", "name: g\ndofs: [{name: m}]\ncomponents:\n  - {type: point_mass, dof: m, mass: 2.0, gravity: 1.0e300}\n"
                   "  - {type: spring_damper, a: m, b: ground, stiffness: 800, damping: 1}\n"
                   "integrator: {method: ida, t_end: 0.1, output_interval: 0.01}\nstatic_start: true\n"}},
       "run {d}/g.yaml --out {d}/out", 2, "g\\.yaml:4:\\d+: .*gravity must be in"},
  };
}

class BadInput : public CliFixture {};

TEST_F(BadInput, EveryProbeExitsTwoWithALocatedMessageAndWritesNothing) {
  ASSERT_EQ(::mkfifo((dir_ / "pipe.csv").c_str(), 0600), 0);
  fs::create_symlink(dir_ / "loop_b.csv", dir_ / "loop_a.csv");
  fs::create_symlink(dir_ / "loop_a.csv", dir_ / "loop_b.csv");
  int rows = 0;
  for (const Probe& p : probes()) {
    SCOPED_TRACE(p.name);
    for (const auto& [name, bytes] : p.files) std::ofstream(dir_ / name, std::ios::binary) << bytes;
    const std::string d = dir_.string();
    const std::string args = std::regex_replace(p.args, std::regex("\\{d\\}"), d);
    const CliResult r = shell("timeout 60 '" + std::string(RAILQUAKE_CLI) + "' " + args);
    EXPECT_EQ(r.exit_code, p.exit_code) << args << "\n" << r.err;
    EXPECT_TRUE(std::regex_search(r.err, std::regex(std::regex_replace(p.pattern, std::regex("\\{d\\}"), d))))
        << "stderr of '" << args << "' does not match /" << p.pattern << "/:\n" << r.err;
    EXPECT_EQ(r.err.find(":1:1:"), std::string::npos) << "located at 1:1: " << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "out")) << args << " wrote " << (dir_ / "out");
    fs::remove_all(dir_ / "out");
    ++rows;
  }
  EXPECT_EQ(rows, 27);  // every probe ran (three added with issue 17: run.ida and run.newmark)
}

}  // namespace
}  // namespace railquake
