// The fleet runner on a cheap stand-in job (a row writes a file computed from its cells and
// input), and manifest parsing: errors name the file and line; resume skips exactly the rows
// that are up to date; a failing or killed row leaves the others whole.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <set>
#include <sstream>

#include "common/provenance.h"
#include "fleet/fleet.h"
#include "fleet/manifest.h"
#include "support/fresh_dir.h"

namespace bt::fleet {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path FreshDir(const std::string& name) { return test_support::FreshDir("bt_fleet_", name); }

void Write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Rows r1..rN, each reading DIR/in/<id>.txt; row "bad" always fails.
struct StandIn {
  fs::path dir;
  std::vector<std::string> ids;
  std::atomic<int> runs{0};
  std::string kill_at;  // A row whose run kills the process (the crash test).

  std::vector<Row> Rows() const {
    std::vector<Row> rows;
    for (const auto& id : ids)
      rows.push_back({id, "test:" + id, {{"input", (dir / "in" / (id + ".txt")).string()}}, ""});
    return rows;
  }
  RowJob Job(const std::string& options = "v1") {
    RowJob job;
    job.tool = "standin";
    job.options_key = options;
    job.headline_columns = {"length"};
    job.inputs = [](const Row& row) {
      return RowInputs{fs::path(row.Cell("input")).parent_path(), {row.Cell("input")}};
    };
    job.run = [this](const Row& row, const fs::path& out) {
      ++runs;
      if (row.id == kill_at) {
        // Rows are committed by the main thread while the next one runs: wait for r1's.
        for (int i = 0; i < 1000 && !fs::exists(dir / "out" / "r1" / kStampFile); ++i)
          ::usleep(10000);
        ::kill(::getpid(), SIGKILL);
      }
      if (row.id == "bad") throw DataError(row.where + ": this row fails");
      const std::string text = Read(row.Cell("input"));
      Write(out / "result.txt", "echo " + text);
      Write(out / "sub" / "more.txt", row.id);
      return json{{"length", text.size()}};
    };
    return job;
  }
  FleetOptions Options(bool force = false) const {
    FleetOptions o;
    o.out_dir = dir / "out";
    o.jobs = 2;
    o.quiet = true;
    o.force = force;
    return o;
  }
};

std::vector<std::string> Statuses(const fs::path& out_dir) {
  std::ifstream in(out_dir / "summary.json");
  const json j = json::parse(in);
  std::vector<std::string> s;
  for (const auto& r : j.at("runs")) s.push_back(r.at("status").get<std::string>());
  return s;
}

TEST(Fleet, RunsEveryRowRecordsTheFailureAndResumes) {
  StandIn t;
  t.dir = FreshDir("resume");
  t.ids = {"r1", "bad", "r3"};
  for (const auto& id : t.ids) Write(t.dir / "in" / (id + ".txt"), "input of " + id);
  const fs::path out = t.dir / "out";

  FleetSummary s = RunFleet([&] { return t.Rows(); }, t.Job(), t.Options());
  EXPECT_EQ(t.runs, 3);
  EXPECT_EQ(s.exit_code, ExitCode::kData);  // The failing row's class.
  EXPECT_EQ(Statuses(out), (std::vector<std::string>{"ok", "failed", "ok"}));
  EXPECT_EQ(Read(out / "r3" / "result.txt"), "echo input of r3");
  EXPECT_EQ(Read(out / "r1" / "sub" / "more.txt"), "r1");
  EXPECT_FALSE(fs::exists(out / "bad")) << "a failing row writes nothing";
  std::ifstream sj(out / "summary.json");
  const json summary = json::parse(sj);
  EXPECT_EQ(summary["runs"][1]["error"], "test:bad: this row fails");
  EXPECT_EQ(summary["runs"][2]["headline"]["length"], std::string("input of r3").size());
  EXPECT_EQ(summary["source"]["sha256"], "");
  // summary.csv: a header and one line per row, in row order.
  std::ifstream csv(out / "summary.csv");
  std::vector<std::string> lines;
  for (std::string l; std::getline(csv, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "id,status,exit_code,error,length");
  EXPECT_EQ(lines[3], "r3,ok,0,,11");

  // Again: the finished rows are skipped, the failed one is tried again.
  t.runs = 0;
  s = RunFleet([&] { return t.Rows(); }, t.Job(), t.Options());
  EXPECT_EQ(t.runs, 1);
  EXPECT_EQ(Statuses(out), (std::vector<std::string>{"skipped", "failed", "skipped"}));
  EXPECT_EQ(Read(out / "summary.csv").find("r3,skipped,0,,11") != std::string::npos, true);

  // A changed input redoes that row only; a deleted output too; new options or --force all.
  t.runs = 0;
  Write(t.dir / "in" / "r3.txt", "changed");
  s = RunFleet([&] { return t.Rows(); }, t.Job(), t.Options());
  EXPECT_EQ(Statuses(out), (std::vector<std::string>{"skipped", "failed", "ok"}));
  EXPECT_EQ(Read(out / "r3" / "result.txt"), "echo changed");
  fs::remove(out / "r1" / "sub" / "more.txt");
  s = RunFleet([&] { return t.Rows(); }, t.Job(), t.Options());
  EXPECT_EQ(Statuses(out), (std::vector<std::string>{"ok", "failed", "skipped"}));
  EXPECT_EQ(Read(out / "r1" / "sub" / "more.txt"), "r1");
  t.runs = 0;
  s = RunFleet([&] { return t.Rows(); }, t.Job("v2"), t.Options());
  EXPECT_EQ(t.runs, 3);
  t.runs = 0;
  s = RunFleet([&] { return t.Rows(); }, t.Job("v2"), t.Options(/*force=*/true));
  EXPECT_EQ(t.runs, 3);
  EXPECT_EQ(Statuses(out), (std::vector<std::string>{"ok", "failed", "ok"}));
  fs::remove_all(t.dir);
}

// A process killed in the middle of a fleet leaves finished rows whole and nothing of the rest;
// the next run redoes exactly the unfinished rows.
TEST(Fleet, KilledRunLeavesNoPartialRowAndResumes) {
  StandIn t;
  t.dir = FreshDir("killed");
  t.ids = {"r1", "r2", "r3"};
  for (const auto& id : t.ids) Write(t.dir / "in" / (id + ".txt"), "input of " + id);
  const fs::path out = t.dir / "out";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    t.kill_at = "r2";
    FleetOptions o = t.Options();
    o.jobs = 1;  // r1 is committed before r2 starts.
    RunFleet([&] { return t.Rows(); }, t.Job(), o);
    _exit(0);
  }
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  EXPECT_TRUE(fs::exists(out / "r1" / kStampFile));
  EXPECT_FALSE(fs::exists(out / "r2"));
  EXPECT_FALSE(fs::exists(out / "r3"));
  EXPECT_FALSE(fs::exists(out / "summary.json")) << "the summary is written at the end only";
  // A leftover temporary of an interrupted atomic write beside r1's files is cleared on commit.
  t.runs = 0;
  RunFleet([&] { return t.Rows(); }, t.Job(), t.Options());
  EXPECT_EQ(t.runs, 2);
  EXPECT_EQ(Statuses(out), (std::vector<std::string>{"skipped", "ok", "ok"}));
  EXPECT_EQ(Read(out / "r2" / "result.txt"), "echo input of r2");
  fs::remove_all(t.dir);
}

TEST(Fleet, StaleTemporariesOfAKilledWriteAreRemoved) {
  StandIn t;
  t.dir = FreshDir("stale");
  t.ids = {"r1"};
  Write(t.dir / "in" / "r1.txt", "x");
  const fs::path out = t.dir / "out";
  Write(out / "r1" / ".result.txt.tmp.999.0", "half a fi");
  RunFleet([&] { return t.Rows(); }, t.Job(), t.Options());
  EXPECT_FALSE(fs::exists(out / "r1" / ".result.txt.tmp.999.0"));
  EXPECT_EQ(Read(out / "r1" / "result.txt"), "echo x");
  fs::remove_all(t.dir);
}

// The thread count changes nothing in the files.
TEST(Fleet, OutputsDoNotDependOnTheThreadCount) {
  StandIn t;
  t.dir = FreshDir("threads");
  for (int i = 1; i <= 12; ++i) t.ids.push_back("r" + std::to_string(i));
  for (const auto& id : t.ids) Write(t.dir / "in" / (id + ".txt"), "input of " + id);
  std::string first;
  for (int jobs : {1, 3, 8}) {
    FleetOptions o = t.Options(true);
    o.jobs = jobs;
    RunFleet([&] { return t.Rows(); }, t.Job(), o);
    std::ifstream in(o.out_dir / "summary.json");
    json j = json::parse(in);
    EXPECT_EQ(j["provenance"]["layout"]["jobs"], jobs);
    j.erase("provenance");
    if (first.empty()) first = j.dump();
    EXPECT_EQ(j.dump(), first) << "jobs " << jobs;
  }
  fs::remove_all(t.dir);
}

// --- Manifests ---------------------------------------------------------------------------

ManifestOptions CalibrateLike(const fs::path& root) {
  ManifestOptions o;
  o.datasets = {"xjtu", "femto", "ims"};
  o.data_root = root;
  return o;
}

TEST(Manifest, HeaderErrorsNameFileAndLine) {
  const fs::path d = FreshDir("header");
  const auto error_of = [&](const std::string& text) {
    Write(d / "runs.csv", text);
    try {
      ReadManifest(d / "runs.csv", CalibrateLike(d));
    } catch (const DataError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string file = (d / "runs.csv").string();
  EXPECT_NE(error_of("# comment\nid,run\na,2_5\n").find(file + ":2: the header needs the columns"),
            std::string::npos);
  EXPECT_NE(error_of("id,dataset,run,colour\n").find(file + ":1: unknown column 'colour'"),
            std::string::npos);
  EXPECT_NE(error_of("").find(file + ": empty manifest"), std::string::npos);
  EXPECT_NE(error_of("id,dataset,run\n").find("no rows"), std::string::npos);
  EXPECT_NE(
      error_of("id,dataset,run\n\"a,xjtu,2_5\n").find(file + ":2: a quoted cell is not closed"),
      std::string::npos);
  fs::remove_all(d);
}

TEST(Manifest, RowErrorsNameFileAndLineAndKeepTheOtherRows) {
  const fs::path d = FreshDir("rows");
  fs::create_directories(d / "runA");
  Write(d / "runs.csv",
        "id,dataset,run,folder,format,bearing,rpm,load_n,fault\n"
        "a,,,runA,xjtu,uer204,2250,11000,outer\n"
        "b,cwru,130,,,,,,\n"                          // 3: not a dataset calibrate takes
        "a,,,runA,xjtu,uer204,2250,,\n"               // 4: duplicate id
        "c,,,missing,xjtu,uer204,2250,,\n"            // 5: unreadable folder
        "d,xjtu,9_9,,,,,,\n"                          // 6: unknown run
        "e,,,runA,xjtu,uer204,fast,,\n"               // 7: rpm not a number
        "../up,,,runA,xjtu,uer204,2250,,\n"           // 8: id unfit for a folder
        "f,xjtu,2_5,,,,,,\n"                          // 9: fine
        "g,,,runA,xjtu,nosuch,2250,,\n"               // 10: unknown bearing
        "h,,,runA,xjtu,uer204,2250,,outer,extra\n");  // 11: too many cells
  const std::vector<Row> rows = ReadManifest(d / "runs.csv", CalibrateLike(d));
  ASSERT_EQ(rows.size(), 10u);
  const std::string f = (d / "runs.csv").string();
  const auto expect_error = [&](std::size_t i, const std::string& line, const std::string& what) {
    EXPECT_EQ(rows[i].error.rfind(f + ":" + line + ": ", 0), 0u) << rows[i].error;
    EXPECT_NE(rows[i].error.find(what), std::string::npos) << rows[i].error;
  };
  EXPECT_EQ(rows[0].error, "");
  EXPECT_EQ(rows[0].Cell("folder"), (d / "runA").lexically_normal().string())
      << "relative to the manifest";
  expect_error(1, "3", "unknown dataset 'cwru'");
  expect_error(2, "4", "duplicate id 'a' (first on line 2)");
  expect_error(3, "5", "cannot be read");
  expect_error(4, "6", "9_9");
  expect_error(5, "7", "rpm 'fast'");
  expect_error(6, "8", "id '../up'");
  EXPECT_EQ(rows[7].error, "");
  EXPECT_EQ(rows[7].Cell("run"), "2_5");
  expect_error(8, "10", "nosuch");
  expect_error(9, "11", "10 cells, the header has 9");
  fs::remove_all(d);
}

// Invalid rows are reported and never run; nothing is written for them.
TEST(Manifest, InvalidRowsWriteNothing) {
  const fs::path d = FreshDir("invalid");
  fs::create_directories(d / "runA");
  Write(d / "runA" / "1.csv", "x");
  Write(d / "runs.csv",
        "id,folder,format,bearing,rpm\nok1,runA,xjtu,uer204,2250\nbad,nowhere,xjtu,uer204,2250\n");
  ManifestCommand c;
  c.manifest = d / "runs.csv";
  c.manifest_options = CalibrateLike(d);
  c.fleet.out_dir = d / "out";
  c.fleet.quiet = true;
  c.job.tool = "standin";
  int runs = 0;
  c.job.run = [&](const Row&, const fs::path& dir) {
    ++runs;
    Write(dir / "x.txt", "x");
    return json::object();
  };
  EXPECT_EQ(RunManifestCommand(c), static_cast<int>(ExitCode::kData));
  EXPECT_EQ(runs, 1);
  EXPECT_TRUE(fs::exists(d / "out" / "ok1" / "x.txt"));
  EXPECT_FALSE(fs::exists(d / "out" / "bad"));
  EXPECT_EQ(Statuses(d / "out"), (std::vector<std::string>{"ok", "invalid"}));
  // The folder's files are the row's inputs: the stamp lists them relative to the folder.
  std::ifstream st(d / "out" / "ok1" / kStampFile);
  const json stamp = json::parse(st);
  ASSERT_EQ(stamp["inputs"].size(), 1u);
  EXPECT_EQ(stamp["inputs"][0]["path"], "1.csv");
  EXPECT_EQ(stamp["inputs"][0]["sha256"], Sha256Hex("x"));
  std::ifstream sj(d / "out" / "summary.json");
  EXPECT_EQ(json::parse(sj)["source"]["sha256"], Sha256File(d / "runs.csv"));
  fs::remove_all(d);
}

}  // namespace
}  // namespace bt::fleet
