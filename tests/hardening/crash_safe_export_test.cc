// Crash-safe exports (issue 7): a writer or CLI killed with SIGKILL partway through leaves, under
// each final file name, either nothing or a complete valid file (the previous or the new one),
// and a rerun succeeds. Temporary files are hidden dot-files that no reader picks up.
//
// The library part runs always: a child process writes recordings through WriteRecording (the
// path every CLI export takes: WriteFileAtomic for text, TempPathFor + CommitTempFile for .mat)
// and is killed the moment its temporary file appears, i.e. mid-write. The CLI part kills
// `calibrate` and `generate` at several points of a run and skips while they are not built.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "hardening/hardening_util.h"
#include "ingest/read_recording.h"
#include "ingest/write_recording.h"
#ifdef BT_HAVE_CALIBRATE
#include "calibrate/calibration_json.h"
#endif

namespace bt::hardening {
namespace {

using bt::ingest::Format;
using Clock = std::chrono::steady_clock;

// A safety bound against a hung child, far above any expected run; never an assertion on speed.
constexpr auto kHangGuard = std::chrono::minutes(20);

// Hidden temporary files (bt::TempPathFor: ".<name>.tmp.<pid>.<counter>") under `dir`.
std::set<std::string> TempFiles(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& f : FilesUnder(dir)) {
    const std::string name = fs::path(f).filename().string();
    if (name.size() > 1 && name[0] == '.' && name.find(".tmp.") != std::string::npos) out.insert(f);
  }
  return out;
}

bool HasTempFile(const fs::path& dir) { return !TempFiles(dir).empty(); }

bt::ingest::Recording BigRecording(std::size_t n, const std::vector<std::string>& names,
                                   double scale) {
  bt::ingest::Recording r;
  r.sample_rate_hz = 12000;
  r.condition.shaft_speed_hz = 29.95;
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, scale);
  for (const auto& name : names) {
    bt::ingest::Channel c{name, "g", std::vector<double>(n)};
    for (auto& x : c.samples) x = g(rng);
    r.channels.push_back(std::move(c));
  }
  return r;
}

/// Forks a child that writes `versions` recordings one after the other to `path`, and kills it
/// as soon as the temporary file of version `kill_during` (0-based) shows up. Returns false if
/// the child finished first.
bool KillWriterMidWrite(const fs::path& path, Format format,
                        const std::vector<bt::ingest::Recording>& versions,
                        std::size_t kill_during) {
  // Leftovers of an earlier killed writer are not this child's progress.
  const std::set<std::string> before = TempFiles(path.parent_path());
  const pid_t pid = ::fork();
  if (pid == 0) {
    for (const auto& r : versions) bt::ingest::WriteRecording(path, r, format);
    ::_exit(0);
  }
  EXPECT_GT(pid, 0);
  // The child shows its progress only through its files: each version is written through a
  // temporary file with its own counter, so the k-th distinct temporary name means version k
  // is being written.
  const auto start = Clock::now();
  std::set<std::string> seen;
  while (Clock::now() - start < kHangGuard) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) return false;
    for (const auto& t : TempFiles(path.parent_path()))
      if (!before.count(t)) seen.insert(t);
    if (seen.size() > kill_during) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      EXPECT_TRUE(WIFSIGNALED(status));
      return true;
    }
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  ADD_FAILURE() << "writer did not finish within the hang guard";
  return false;
}

// Killed while writing the first version: nothing under the final name. Killed while writing
// the second: the first, complete. In both cases a later write succeeds and readers of the
// folder ignore the leftover temporary file.
void CheckFormat(Format format, const fs::path& dir, const std::string& file,
                 const std::vector<std::string>& channels, std::size_t samples) {
  const fs::path path = dir / file;
  const std::vector<bt::ingest::Recording> versions = {BigRecording(samples, channels, 0.5),
                                                       BigRecording(samples / 2, channels, 0.25)};
  bool killed = KillWriterMidWrite(path, format, versions, 0);
  if (killed) {
    EXPECT_FALSE(fs::exists(path)) << "a partial file was left under the final name";
  }
  fs::remove(path);
  killed = KillWriterMidWrite(path, format, versions, 1);
  ASSERT_TRUE(fs::exists(path));
  const auto back = bt::ingest::ReadRecording(path, format);
  EXPECT_EQ(back.num_samples(), killed ? samples : samples / 2)
      << "final file is not a complete version";
  EXPECT_EQ(back.channels.size(), channels.size());
  // Rerun after the kill, into the folder that still holds the dead writer's temporary file.
  bt::ingest::WriteRecording(path, versions[1], format);
  EXPECT_EQ(bt::ingest::ReadRecording(path, format).num_samples(), samples / 2);
}

TEST(CrashSafeWriters, KilledTextWriterLeavesNoPartialFile) {
  TempDir tmp;
  // ~8 MB of text: long enough to be caught mid-write.
  CheckFormat(Format::kXjtu, tmp / "35Hz12kN/Bearing1_1", "7.csv", {"horizontal", "vertical"},
              200000);
  // The run folder still lists exactly the one snapshot: temporary files are not snapshots.
  const auto refs = bt::ingest::MakeReader(Format::kXjtu)->ListRun(tmp / "35Hz12kN/Bearing1_1");
  ASSERT_EQ(refs.size(), 1u);
  EXPECT_EQ(refs[0].path.filename(), "7.csv");
}

TEST(CrashSafeWriters, KilledMatWriterLeavesNoPartialFile) {
  TempDir tmp;
  CheckFormat(Format::kCwru, tmp / "cwru", "105.mat", {"DE", "FE", "BA"}, 2000000);
}

// ---------------------------------------------------------------------------------------------
// CLIs.

/// An XJTU-like run: healthy noise, then an outer-race impulse train at BPFO and broadband
/// noise growing exponentially (a run-to-failure trend calibrate can fit). uer204 at 2250 rpm.
void WriteDegradingRun(const fs::path& dir, int snapshots, std::size_t rows) {
  bt::ingest::Recording r;
  r.sample_rate_hz = 25600;
  const double bpfo_hz = 114.7, resonance_hz = 3000;
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int k = 1; k <= snapshots; ++k) {
    const double growth = k <= snapshots / 2 ? 0.0 : std::exp(0.45 * (k - snapshots / 2)) - 1.0;
    r.channels = {{"horizontal", "g", std::vector<double>(rows)},
                  {"vertical", "g", std::vector<double>(rows)}};
    for (std::size_t i = 0; i < rows; ++i) {
      const double t = static_cast<double>(i) / r.sample_rate_hz;
      const double since = std::fmod(t, 1.0 / bpfo_hz);
      const double impulse =
          std::exp(-since * 800) * std::sin(2 * std::numbers::pi * resonance_hz * since);
      for (auto& c : r.channels)
        c.samples[i] = 0.1 * (1 + 0.3 * growth) * g(rng) + 0.2 * growth * impulse;
    }
    bt::ingest::WriteRecording(dir / (std::to_string(k) + ".csv"), r, Format::kXjtu);
  }
}

/// Checks every file under `out` that has a final (non-temporary) name: JSON parses (and a
/// calibration loads), CSV reads as XJTU, SVG is closed, anything else has the size of the
/// same file in the complete reference run `ref`.
void ExpectOnlyCompleteFiles(const fs::path& out, const fs::path& ref) {
  for (const auto& rel : FilesUnder(out)) {
    const fs::path p = out / rel;
    const std::string name = p.filename().string();
    if (name[0] == '.' && name.find(".tmp.") != std::string::npos) continue;  // Hidden temporary.
    const std::string bytes = ReadBytes(p);
    if (p.extension() == ".json") {
      EXPECT_TRUE(nlohmann::json::accept(bytes)) << rel << " is not complete JSON";
#ifdef BT_HAVE_CALIBRATE
      if (nlohmann::json::accept(bytes) &&
          nlohmann::json::parse(bytes).contains("schema_version") &&
          nlohmann::json::parse(bytes).at("schema_version") ==
              bt::calibrate::kCalibrationSchemaVersion) {
        EXPECT_NO_THROW(bt::calibrate::LoadCalibration(p)) << rel;
      }
#endif
    } else if (p.extension() == ".csv") {
      EXPECT_NO_THROW(bt::ingest::ReadRecording(p, Format::kXjtu)) << rel;
      if (fs::exists(ref / rel)) {
        EXPECT_EQ(bytes.size(), fs::file_size(ref / rel)) << rel;
      }
    } else if (p.extension() == ".svg") {
      EXPECT_NE(bytes.rfind("</svg>"), std::string::npos) << rel << " is cut short";
    } else if (fs::exists(ref / rel)) {
      EXPECT_EQ(bytes.size(), fs::file_size(ref / rel))
          << rel << " differs in size from the complete run";
    }
  }
}

struct Kill {
  double fraction = 0;         ///< Of the reference run's wall time; ignored when at_first_temp.
  bool at_first_temp = false;  ///< Kill when the first temporary output file appears.
};

/// Runs `argv` and kills it per `kill`; returns true if it was killed before it finished.
bool RunAndKill(const std::vector<std::string>& argv, const fs::path& out, const fs::path& log,
                Kill kill, Clock::duration reference) {
  fs::create_directories(log);
  const pid_t pid = SpawnCli(argv, log / "stdout.txt", log / "stderr.txt");
  EXPECT_GT(pid, 0);
  const auto start = Clock::now();
  const auto when = std::chrono::duration_cast<Clock::duration>(reference * kill.fraction);
  while (Clock::now() - start < kHangGuard) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) return false;
    if (kill.at_first_temp ? HasTempFile(out) : Clock::now() - start >= when) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return true;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  ADD_FAILURE() << "CLI did not finish within the hang guard";
  return false;
}

/// Kills `argv` (which writes under `out`) at several points, checks what is left, then reruns.
void KillAtSeveralPoints(const std::vector<std::string>& argv, const fs::path& out,
                         const fs::path& scratch) {
  // A complete reference run, moved aside.
  const auto t0 = Clock::now();
  const CliResult ref_run = RunCli(argv, scratch / "log_ref");
  const auto reference = Clock::now() - t0;
  ASSERT_EQ(ref_run.exit_code, 0) << "reference run failed:\n" << ref_run.err;
  const fs::path ref = scratch / "reference";
  fs::rename(out, ref);
  int killed = 0;
  const std::vector<Kill> kills = {{0.0, true}, {0.15}, {0.4}, {0.7}, {0.95}};
  for (std::size_t i = 0; i < kills.size(); ++i) {
    SCOPED_TRACE("kill " + std::to_string(i));
    fs::remove_all(out);
    if (RunAndKill(argv, out, scratch / ("log_" + std::to_string(i)), kills[i], reference))
      ++killed;
    ExpectOnlyCompleteFiles(out, ref);
  }
  EXPECT_GT(killed, 0) << "every run finished before it could be killed";
  // After the last kill, rerun over the leftovers: it succeeds and produces the complete set.
  const CliResult rerun = RunCli(argv, scratch / "log_rerun");
  EXPECT_EQ(rerun.exit_code, 0) << rerun.err;
  ExpectOnlyCompleteFiles(out, ref);
  std::set<std::string> finals;
  for (const auto& f : FilesUnder(out))
    if (fs::path(f).filename().string()[0] != '.') finals.insert(f);
  EXPECT_EQ(finals, FilesUnder(ref));
}

std::vector<std::string> CalibrateArgs(const fs::path& cli, const fs::path& run,
                                       const fs::path& out) {
  return {cli.string(),
          "--folder",
          run.string(),
          "--format",
          "xjtu",
          "--bearing",
          "uer204",
          "--rpm",
          "2250",
          "--load",
          "11000",
          "--fault",
          "outer",
          "--out",
          (out / "cal.json").string(),
          "--report",
          (out / "report").string(),
          "--quiet"};
}

TEST(CrashSafeClis, CalibrateKilledPartwayLeavesNoPartialOutput) {
  const fs::path cli = CliPath("calibrate");
  if (cli.empty()) GTEST_SKIP() << "the 'calibrate' CLI is not built yet (looked in BT_BIN_DIR)";
  TempDir tmp;
  const fs::path run = tmp / "in/37.5Hz11kN/Bearing2_5";
  WriteDegradingRun(run, 24, 8192);
  KillAtSeveralPoints(CalibrateArgs(cli, run, tmp / "out"), tmp / "out", tmp.path());
}

TEST(CrashSafeClis, GenerateKilledPartwayLeavesNoPartialOutput) {
  const fs::path calibrate = CliPath("calibrate"), generate = CliPath("generate");
  if (calibrate.empty() || generate.empty())
    GTEST_SKIP()
        << "the 'calibrate' and 'generate' CLIs are not both built yet (looked in BT_BIN_DIR)";
  TempDir tmp;
  const fs::path run = tmp / "in/37.5Hz11kN/Bearing2_5";
  WriteDegradingRun(run, 24, 8192);
  const CliResult cal = RunCli(CalibrateArgs(calibrate, run, tmp / "cal"), tmp / "log_cal");
  ASSERT_EQ(cal.exit_code, 0) << cal.err;
  KillAtSeveralPoints({generate.string(), "--from", (tmp / "cal/cal.json").string(), "--out",
                       (tmp / "out").string(), "--seed", "3"},
                      tmp / "out", tmp.path());
}

}  // namespace
}  // namespace bt::hardening
