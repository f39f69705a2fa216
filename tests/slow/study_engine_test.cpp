// The study engine run as a user runs it (railquake study run, a real subprocess): a study
// killed with SIGKILL in the middle and run again ends with exactly the store and the fits
// of an uninterrupted run (no case lost, none duplicated); --jobs 1, --jobs 2 and mpirun
// -np 2 (one worker rank; rank 0 only writes) give identical stores apart from timings; a case whose solver
// fails is stored as failed with the solver's reason and the study completes.
//
// The study is small on purpose: a 2-car train on three sub cases of the model line, 1 s
// coupled windows, three PGA levels (Debug: about 15 s a case).
#include <gtest/gtest.h>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "../cli_support.h"
#include "railquake/study/fragility_store.h"

extern char** environ;

namespace railquake {
namespace {

namespace fs = std::filesystem;
using testing::read_file;

const std::string kModels = std::string(RAILQUAKE_SOURCE_DIR) + "/models";

class StudyRuns : public testing::CliFixture {
 protected:
  std::string study(const std::string& extra) const {
    const auto path = dir_ / "quick.yaml";
    std::ofstream(path) << "study: fragility\nname: quick\nline: " << kModels
                        << "/line_6300.csv\nmotions:\n  - {name: II, synthesis: " << kModels
                        << "/motions/l2_spectrum_II_g2.yaml, seed: 1}\ntrain: {cars: 2}\n"
                           "search: {method: bracketing, pga_min_gal: 400, pga_max_gal: 1200, step_gal: 400}\n"
                           "fit: {bootstrap: 20, seed: 1}\n"
                        << extra;
    return path.string();
  }
  // Starts `railquake args...` and kills it with SIGKILL once its store (out/study.sqlite)
  // holds a finished case (polled every 100 ms, at most 10 min). Returns the number of done
  // cases seen then, or -1 when the run ended before it was killed (a failure of the test).
  int kill_after_first_done(std::vector<std::string> args, const std::string& out, const std::string& name) const {
    fs::create_directories(out);
    args.insert(args.begin(), RAILQUAKE_CLI);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, (dir_ / (name + ".out")).c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, (dir_ / (name + ".err")).c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t pid = 0;
    const int spawned = posix_spawn(&pid, RAILQUAKE_CLI, &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (spawned != 0) return -1;
    int done = 0;
    for (int k = 0; k < 6000 && done == 0; ++k) {  // at most 10 min
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (!fs::exists(out + "/study.sqlite")) continue;
      try {
        CaseStore s(out + "/study.sqlite", CaseStore::Mode::read_only);
        for (const CaseRecord& c : s.records()) done += c.status == CaseStatus::done ? 1 : 0;
      } catch (const StoreError&) {
        // created but not yet a store (its first transaction is under way)
      }
    }
    if (::kill(pid, SIGKILL) != 0) return -1;
    int status = 0;
    if (::waitpid(pid, &status, 0) != pid || !WIFSIGNALED(status)) return -1;  // it ended before it was killed
    return done;
  }
  std::string dump(const std::string& out) const {
    StudyStore s((dir_ / out / "study.sqlite").string());
    return s.dump(false);
  }
  // The fits and counts, without the wall times and the thread count.
  std::string fits(const std::string& out) const {
    static const std::regex timing("\"(jobs|wall_seconds|sum_of_sub_case_wall_s|longest_sub_case_wall_s)\": [-+.0-9e]+");
    const std::string j = std::regex_replace(read_file(dir_ / out / "fragility.json"), timing, "");
    return read_file(dir_ / out / "fragility_counts.csv") + read_file(dir_ / out / "fragility_units.csv") + j;
  }
};

TEST_F(StudyRuns, KilledStudyResumesToTheUninterruptedResultAndThreadsAndRanksAgree) {
  const std::string file = study("run: {lead_s: 0.5, tail_s: 0.5}\nsub_cases: [40, 41, 42]\n");
  const auto ref = run("study run '" + file + "' --out '" + (dir_ / "ref").string() + "' --jobs 1 --no-plot");
  ASSERT_EQ(ref.exit_code, 0) << ref.out << ref.err;
  const std::string reference = dump("ref");
  EXPECT_NE(reference.find("II/42"), std::string::npos) << reference;
  EXPECT_EQ(reference.find("running"), std::string::npos) << reference;

  const auto two = run("study run '" + file + "' --out '" + (dir_ / "j2").string() + "' --jobs 2 --no-plot");
  ASSERT_EQ(two.exit_code, 0) << two.out << two.err;
  EXPECT_EQ(dump("j2"), reference);
  EXPECT_EQ(fits("j2"), fits("ref"));

  // Kill -9 once the first case is committed (the second is then running).
  const std::string out = (dir_ / "killed").string();
  const int done = kill_after_first_done({"study", "run", file, "--out", out, "--jobs", "1", "--no-plot"}, out, "killed");
  ASSERT_GE(done, 1) << "the study ended before it was killed, or did not start";
  {
    StudyStore s(out + "/study.sqlite");
    int finished = 0;
    for (const StoredCase& c : s.list()) finished += c.status != CaseStatus::running ? 1 : 0;
    EXPECT_LT(finished, 3) << s.dump(true);
  }
  const auto resumed = run("study run '" + file + "' --out '" + out + "' --jobs 1 --no-plot");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out << resumed.err;
  EXPECT_NE(resumed.out.find(std::to_string(done) + " from the store"), std::string::npos) << resumed.out;
  EXPECT_EQ(dump("killed"), reference);  // none lost, none duplicated (keys are unique), same numbers
  EXPECT_EQ(fits("killed"), fits("ref"));

  // Once more: everything from the store, nothing run.
  const auto again = run("study run '" + file + "' --out '" + out + "' --jobs 2 --no-plot");
  ASSERT_EQ(again.exit_code, 0) << again.out << again.err;
  EXPECT_NE(again.out.find("ran 0 case(s)"), std::string::npos) << again.out;

  if (std::string(RAILQUAKE_MPIEXEC).empty()) {
    GTEST_SKIP() << "built without MPI: the mpirun comparison is not run";
  }
  // Open MPI refuses to run as root unless told (CI runs as root).
  const auto mpi = shell("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 '" + std::string(RAILQUAKE_MPIEXEC) +
                         "' --oversubscribe -np 2 '" + RAILQUAKE_CLI + "' study run '" + file + "' --out '" +
                         (dir_ / "mpi").string() + "' --no-plot");
  ASSERT_EQ(mpi.exit_code, 0) << mpi.out << mpi.err;
  EXPECT_NE(mpi.out.find("on 1 MPI worker rank(s)"), std::string::npos) << mpi.out;
  EXPECT_EQ(dump("mpi"), reference);
  EXPECT_EQ(fits("mpi"), fits("ref"));
}

// A full disk in the middle of 'study run' (issue 16: a StoreError from a worker thread
// aborted the program, exit 134). RLIMIT_FSIZE stands for the disk: with SIGXFSZ ignored,
// every write past the limit fails with EFBIG, as one on a full disk fails with ENOSPC. At
// each limit the run must exit 1 with the store's message (no crash), write no result
// table, and a run with room must then end with the store and the counts of an
// uninterrupted run. On one sub case the limits put the failure at the store's creation
// (24 KiB), inside the case (120 KiB) and after the case was committed (184 KiB; measured
// on this machine with the store of issue 17, whose commits write the shared cases row and
// the fragility rows: the window after the commit and before the run's end is 180-192 KiB;
// it was 140 KiB with the store before. The test holds wherever the failure falls, and asks
// only that one of them resumed from a finished case).
TEST_F(StudyRuns, AFullDiskStopsTheRunWithAMessageAndItResumesToTheSameResult) {
  const std::string file = study("run: {lead_s: 0.5, tail_s: 0.5}\nsub_cases: [40]\n");
  const auto ref = run("study run '" + file + "' --out '" + (dir_ / "ref").string() + "' --jobs 1 --no-plot");
  ASSERT_EQ(ref.exit_code, 0) << ref.err;
  const std::string reference = dump("ref");
  const std::string counts = read_file(dir_ / "ref" / "fragility_counts.csv");
  int resumed_from_store = 0;
  for (int kib : {24, 120, 184}) {
    SCOPED_TRACE("limit " + std::to_string(kib) + " KiB");
    const std::string name = "full" + std::to_string(kib);
    const fs::path out = dir_ / name;
    const auto full = shell("bash -c \"trap '' XFSZ; ulimit -f " + std::to_string(kib) + "; exec '" +
                            std::string(RAILQUAKE_CLI) + "' study run '" + file + "' --out '" + out.string() +
                            "' --jobs 1 --no-plot\"");
    EXPECT_EQ(full.exit_code, 1) << full.out << full.err;
    EXPECT_NE(full.err.find("railquake: error: study store"), std::string::npos) << full.err;
    for (const char* table : {"fragility_units.csv", "fragility_counts.csv", "fragility_runs.csv", "fragility.json"})
      EXPECT_FALSE(fs::exists(out / table)) << table;
    const auto again = run("study run '" + file + "' --out '" + out.string() + "' --jobs 1 --no-plot");
    ASSERT_EQ(again.exit_code, 0) << again.err;
    resumed_from_store += again.out.find(" 0 from the store") == std::string::npos ? 1 : 0;
    EXPECT_EQ(dump(name), reference);  // none lost, none duplicated, the same numbers
    EXPECT_EQ(read_file(out / "fragility_counts.csv"), counts);
  }
  EXPECT_GE(resumed_from_store, 1) << "no limit left a finished case to resume from";
}

TEST_F(StudyRuns, AFailedCaseIsStoredWithItsReasonAndTheStudyCompletes) {
  // 40 IDA steps cannot reach the end of a 1 s window; no Newmark retry: every run fails.
  const std::string file = study("run: {lead_s: 0.5, tail_s: 0.5, max_steps: 40, fallback: none}\nsub_cases: [40, 41]\n");
  const std::string out = (dir_ / "f").string();
  const auto r = run("study run '" + file + "' --out '" + out + "' --jobs 2 --no-plot");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;  // completed, with failures
  EXPECT_NE(r.out.find("2 failed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("4 unit(s) without a result"), std::string::npos) << r.out;
  StudyStore s(out + "/study.sqlite");
  const auto rows = s.list();
  ASSERT_EQ(rows.size(), 2u);
  for (const StoredCase& c : rows) {
    EXPECT_EQ(c.status, CaseStatus::failed);
    EXPECT_NE(c.reason.find("max_steps"), std::string::npos) << c.reason;  // the solver's own reason
    const auto full = s.find(c.key);
    ASSERT_FALSE(full->result.runs.empty());
    EXPECT_FALSE(full->result.runs[0].ok);
  }
  const auto st = run("study status '" + file + "' --out '" + out + "'");
  EXPECT_EQ(st.exit_code, 0);
  EXPECT_NE(st.out.find("2 failed"), std::string::npos) << st.out;
  EXPECT_NE(st.out.find("max_steps"), std::string::npos) << st.out;
  // Failed cases are finished: a second run does not redo them (unless --retry-failed).
  const auto again = run("study run '" + file + "' --out '" + out + "' --jobs 2 --no-plot");
  EXPECT_NE(again.out.find("ran 0 case(s)"), std::string::npos) << again.out;
}


// The shake-table study through the same engine (issue 17): `railquake study run` of a
// `study: shake_table` file on one and two threads, killed with SIGKILL once its first case
// is committed and resumed, and under mpirun, gives the same store (apart from timings) and
// the same result files (apart from the wall times) as one uninterrupted run; and
// `railquake shake-table`, its alias, gives them too.
TEST_F(StudyRuns, AKilledShakeTableStudyResumesToTheUninterruptedResult) {
  const auto file = dir_ / "st.yaml";
  std::ofstream(file) << "study: shake_table\nname: st\nvehicle: " << kModels
                      << "/vehicle_shinkansen.yaml\nspeeds_kmh: [0]\nfrequencies_hz: [1.5, 2.0, 2.5, 3.0]\n"
                         "input: {cycles: 3, ramp_cycles: 1, settle_time: 0.2}\n"
                         "search: {amplitude_min: 0.02, amplitude_max: 0.2, sweep_points: 3, resolution: 0.02}\n";
  auto store_dump = [&](const std::string& out) {
    CaseStore s((dir_ / out / "study.sqlite").string(), CaseStore::Mode::read_only);
    return s.dump_cases(false);
  };
  // The result files without their timing fields (wall_s in the limits CSV, wall and CPU
  // seconds in the JSON).
  auto results = [&](const std::string& out) {
    static const std::regex json_timing("\"(wall_seconds|cpu_seconds)\": ?[-+.0-9e]+");
    std::string csv;
    std::istringstream lines(read_file(dir_ / out / "shake_table.csv"));
    for (std::string line; std::getline(lines, line);) {
      // wall_s is the 9th column
      std::size_t at = 0;
      for (int k = 0; k < 8 && at != std::string::npos; ++k) at = line.find(',', at + 1);
      const std::size_t end = line.find(',', at + 1);
      csv += at == std::string::npos ? line : line.substr(0, at) + line.substr(end);
      csv += "\n";
    }
    return csv + read_file(dir_ / out / "shake_table_runs.csv") +
           std::regex_replace(read_file(dir_ / out / "shake_table.json"), json_timing, "");
  };
  const auto ref = run("study run '" + file.string() + "' --out '" + (dir_ / "ref").string() + "' --jobs 1 --no-plot");
  ASSERT_EQ(ref.exit_code, 0) << ref.out << ref.err;
  const std::string reference = store_dump("ref"), reference_results = results("ref");
  EXPECT_NE(reference.find("v0_f3 | shake_table"), std::string::npos) << reference;
  EXPECT_EQ(reference.find("running"), std::string::npos) << reference;

  const auto two = run("study run '" + file.string() + "' --out '" + (dir_ / "j2").string() + "' --jobs 2 --no-plot");
  ASSERT_EQ(two.exit_code, 0) << two.out << two.err;
  EXPECT_EQ(store_dump("j2"), reference);
  EXPECT_EQ(results("j2"), reference_results);

  const auto alias = run("shake-table '" + file.string() + "' --out '" + (dir_ / "alias").string() + "' --no-plot");
  ASSERT_EQ(alias.exit_code, 0) << alias.out << alias.err;
  EXPECT_EQ(results("alias"), reference_results);

  // Kill -9 once the first case is committed.
  const std::string out = (dir_ / "killed").string();
  const int done =
      kill_after_first_done({"study", "run", file.string(), "--out", out, "--jobs", "1", "--no-plot"}, out, "killed");
  ASSERT_GE(done, 1) << "the study ended before it was killed, or did not start";
  int finished = 0;
  {
    CaseStore s(out + "/study.sqlite", CaseStore::Mode::read_only);
    for (const CaseRecord& c : s.records()) finished += c.status != CaseStatus::running ? 1 : 0;
    EXPECT_LT(finished, 4) << s.dump_cases(true);
  }
  const auto resumed = run("study run '" + file.string() + "' --out '" + out + "' --jobs 1 --no-plot");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out << resumed.err;
  EXPECT_NE(resumed.out.find(std::to_string(finished) + " from the store"), std::string::npos) << resumed.out;
  EXPECT_EQ(store_dump("killed"), reference);  // none lost, none duplicated, the same numbers
  EXPECT_EQ(results("killed"), reference_results);
  const auto status_out = run("study status '" + file.string() + "' --out '" + out + "'");
  EXPECT_NE(status_out.out.find("4 case(s): 4 done, 0 failed, 0 interrupted, 0 stale, 0 missing"), std::string::npos)
      << status_out.out;

  if (std::string(RAILQUAKE_MPIEXEC).empty()) GTEST_SKIP() << "built without MPI: the mpirun comparison is not run";
  const auto mpi = shell("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 '" + std::string(RAILQUAKE_MPIEXEC) +
                         "' --oversubscribe -np 2 '" + RAILQUAKE_CLI + "' study run '" + file.string() + "' --out '" +
                         (dir_ / "mpi").string() + "' --no-plot");
  ASSERT_EQ(mpi.exit_code, 0) << mpi.out << mpi.err;
  EXPECT_NE(mpi.out.find("on 1 MPI worker rank(s)"), std::string::npos) << mpi.out;
  EXPECT_EQ(store_dump("mpi"), reference);
  EXPECT_EQ(results("mpi"), reference_results);
}


// The line-response kind under mpirun -np 2 (the same generic runner as the fragility and
// shake-table kinds): the same store (apart from timings) and result files (apart from the
// wall and CPU times) as two threads.
TEST_F(StudyRuns, ALineResponseStudyUnderMpiEqualsTheThreadedRun) {
  if (std::string(RAILQUAKE_MPIEXEC).empty()) GTEST_SKIP() << "built without MPI";
  const std::string source = RAILQUAKE_SOURCE_DIR;
  const auto file = dir_ / "lr.yaml";
  std::ofstream(file) << "study: line_response\nname: lr\nline: " << kModels << "/line_6300.csv\nmotions:\n"
                      << "  - {name: elcentro, record: " << source
                      << "/tests/data/records/elcentro_1940_ns_chopra.AT2, pga_gal: 400}\n"
                      << "  - {name: chinohills, record: " << source
                      << "/tests/data/records/chinohills_2008_rsn8883_360.AT2, pga_gal: 300}\n"
                      << "structure: {law: trilinear, yaw: true}\nt_end: 2.0\n";
  auto results = [&](const std::string& out) {
    static const std::regex timing("\"(wall_seconds|cpu_seconds)\": ?[-+.0-9e]+");
    return read_file(dir_ / out / "line_response_blocks.csv") + read_file(dir_ / out / "line_response_joints.csv") +
           std::regex_replace(read_file(dir_ / out / "line_response.json"), timing, "");
  };
  auto store_dump = [&](const std::string& out) {
    CaseStore s((dir_ / out / "study.sqlite").string(), CaseStore::Mode::read_only);
    return s.dump_cases(false);
  };
  const auto threads = run("study run '" + file.string() + "' --out '" + (dir_ / "j2").string() + "' --jobs 2 --no-plot");
  ASSERT_EQ(threads.exit_code, 0) << threads.out << threads.err;
  const auto mpi = shell("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 '" + std::string(RAILQUAKE_MPIEXEC) +
                         "' --oversubscribe -np 2 '" + RAILQUAKE_CLI + "' study run '" + file.string() + "' --out '" +
                         (dir_ / "mpi").string() + "' --no-plot");
  ASSERT_EQ(mpi.exit_code, 0) << mpi.out << mpi.err;
  EXPECT_NE(mpi.out.find("on 1 MPI worker rank(s)"), std::string::npos) << mpi.out;
  EXPECT_EQ(store_dump("mpi"), store_dump("j2"));
  EXPECT_EQ(results("mpi"), results("j2"));
}

}  // namespace
}  // namespace railquake
