// The same manifest under mpirun -np 3 (rank 0 hands out and writes, ranks 1 and 2 run rows,
// one of which fails) gives the files of the serial run, byte for byte, and the same summary
// apart from its provenance (the process layout).
#include <gtest/gtest.h>

#include "fleet_fixture.h"
#include "support/fresh_dir.h"
#include "support/run_cli.h"

namespace bt::fleet {
namespace {

namespace fs = std::filesystem;
using test_support::Exec;

const std::string kMpirun = std::string(BT_MPIRUN) + " --oversubscribe --allow-run-as-root -np 3";

TEST(FleetMpi, ThreeRanksMatchTheSerialRun) {
  const fs::path d = test_support::FreshDir("bt_fleetmpi_", "calibrate");
  const fs::path manifest = test::WriteManifest(d, 2);
  const std::string cmd =
      "calibrate --quiet --manifest " + manifest.string() + " --out-dir " + (d / "out").string();
  const auto serial = Exec(cmd + " --jobs 1");
  ASSERT_EQ(serial.code, 3) << serial.out;
  fs::rename(d / "out", d / "serial");
  const auto mpi = Exec(cmd, kMpirun);
  // Rank 0's exit code is mpirun's: the failing row's.
  EXPECT_EQ(mpi.code, 3) << mpi.out;
  test::ExpectSameTree(d / "serial", d / "out");
  const auto summary = nlohmann::json::parse(test::ReadText(d / "out" / "summary.json"));
  EXPECT_EQ(summary["provenance"]["layout"]["mpi_ranks"], 3);
  EXPECT_EQ(summary["provenance"]["layout"]["jobs"], 0) << "rank 0 runs no row itself";
  EXPECT_EQ(summary["counts"]["failed"], 1);
  // A second run under mpirun skips the finished rows and stops its workers cleanly.
  const auto again = Exec(cmd, kMpirun);
  EXPECT_EQ(again.code, 3) << again.out;
  EXPECT_EQ(nlohmann::json::parse(test::ReadText(d / "out" / "summary.json"))["counts"]["skipped"],
            2);
  fs::remove_all(d);
}

TEST(FleetMpi, BadManifestStopsEveryRank) {
  const fs::path d = test_support::FreshDir("bt_fleetmpi_", "bad");
  std::ofstream(d / "runs.csv") << "id,run\nx,2_5\n";
  const auto r = Exec(
      "calibrate --manifest " + (d / "runs.csv").string() + " --out-dir " + (d / "out").string(),
      kMpirun);
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find(":1: the header needs"), std::string::npos) << r.out;
  fs::remove_all(d);
}

}  // namespace
}  // namespace bt::fleet
