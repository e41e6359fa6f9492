// The dataset catalog: geometries against independently published numbers, runs and records
// against the dataset papers' and pages' tables (docs/references.md), and rejection of unknown
// ids.
#include <unistd.h>

#include <cmath>

#include "ingest/catalog.h"
#include "ingest/fixtures.h"

namespace bt::ingest {
namespace {

// BPFO and BPFI per shaft revolution, n/2·(1 ∓ d/D·cos φ) ([RandallAntoni2011]).
double BpfoOrder(const BearingGeometry& g) {
  return g.num_balls / 2.0 *
         (1 - g.ball_diameter_m / g.pitch_diameter_m * std::cos(g.contact_angle_rad));
}
double BpfiOrder(const BearingGeometry& g) {
  return g.num_balls / 2.0 *
         (1 + g.ball_diameter_m / g.pitch_diameter_m * std::cos(g.contact_angle_rad));
}

// Declared first: the catalog must load when the working folder is not the checkout.
TEST(Catalog, LoadsFromAnyWorkingFolder) {
  const auto old = std::filesystem::current_path();
  std::filesystem::current_path("/");
  EXPECT_NO_THROW(CatalogBearingIds());
  std::filesystem::current_path(old);
}

TEST(Catalog, Uer204Geometry) {
  const BearingGeometry& g = CatalogBearing("uer204");
  EXPECT_DOUBLE_EQ(g.ball_diameter_m, 7.92e-3);
  EXPECT_DOUBLE_EQ(g.pitch_diameter_m, 34.55e-3);
  EXPECT_EQ(g.num_balls, 8);
  EXPECT_EQ(g.contact_angle_rad, 0.0);
  EXPECT_NEAR(BpfoOrder(g), 3.08307, 1e-5);  // Orders of docs/signal.md §2.1.
  EXPECT_NEAR(BpfiOrder(g), 4.91693, 1e-5);
}

// CWRU's published multipliers ([CWRU] bearing table) follow from the catalog geometry; the fan-end
// bearing only matches with 8 balls.
TEST(Catalog, CwruGeometriesReproducePublishedMultipliers) {
  EXPECT_NEAR(BpfoOrder(CatalogBearing("6205")), 3.5848, 2e-4);
  EXPECT_NEAR(BpfiOrder(CatalogBearing("6205")), 5.4152, 2e-4);
  EXPECT_NEAR(BpfoOrder(CatalogBearing("6203-cwru-fe")), 3.0530, 3e-4);
  EXPECT_NEAR(BpfiOrder(CatalogBearing("6203-cwru-fe")), 4.9469, 3e-4);
}

TEST(Catalog, OtherGeometries) {
  EXPECT_NEAR(BpfoOrder(CatalogBearing("6203")), 3.0543, 1e-4);  // docs/signal.md §2.1.
  EXPECT_NEAR(BpfoOrder(CatalogBearing("6203-mtk")), 3.0706, 1e-4);
  const auto& za = CatalogBearing("za2115");
  EXPECT_NEAR(za.contact_angle_rad * 180 / M_PI, 15.17, 1e-12);
  EXPECT_NEAR(BpfoOrder(za) * 2000 / 60, 236.40, 0.01);  // ZA-2115 at 2000 rpm.
  EXPECT_NEAR(BpfoOrder(CatalogBearing("femto")) * 30, 168.34, 0.01);
  EXPECT_EQ(CatalogBearingIds().size(), 7u);
}

TEST(Catalog, UnknownBearingListsIds) {
  try {
    CatalogBearing("6206");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("uer204"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("za2115"), std::string::npos);
  }
}

TEST(Catalog, XjtuBearing2_5) {
  for (const char* id : {"2_5", "Bearing2_5"}) {
    const RunSpec run = ResolveRun("xjtu", id, "/data");
    EXPECT_EQ(run.run_id, "2_5");
    EXPECT_EQ(run.format, Format::kXjtu);
    EXPECT_EQ(run.expected_snapshots, 339);
    EXPECT_EQ(run.failed_element, FaultType::kOuterRace);
    EXPECT_EQ(run.condition.shaft_speed_hz, 37.5);
    EXPECT_EQ(run.condition.radial_load_n, 11000);
    EXPECT_EQ(run.sample_rate_hz, 25600);
    EXPECT_EQ(run.snapshot_interval_s, 60);
    EXPECT_EQ(run.snapshot_length, 32768);
    EXPECT_EQ(run.bearing.id, "uer204");
    EXPECT_EQ(run.folder, std::filesystem::path("/data/XJTU-SY/37.5Hz11kN/Bearing2_5"));
    EXPECT_GE(run.searched.size(), 4u);
  }
}

// [Lei2019XJTU] Table 3, [XJTUSYIntro] Table 2: files × 1 min equals the lifetime in every row.
TEST(Catalog, XjtuFileCountsMatchLifetimes) {
  ASSERT_EQ(CatalogRunIds("xjtu").size(), 15u);
  long total = 0;
  for (const auto& id : CatalogRunIds("xjtu")) {
    const RunSpec run = ResolveRun("xjtu", id, "/data");
    total += run.expected_snapshots;
    EXPECT_GT(run.expected_snapshots, 0) << id;
  }
  EXPECT_EQ(total, 123 + 161 + 158 + 122 + 52 + 491 + 161 + 533 + 42 + 339 + 2538 + 2496 + 371 +
                       1515 + 114);
  EXPECT_EQ(ResolveRun("xjtu", "1_4", "/d").failed_element, FaultType::kCage);
  EXPECT_EQ(ResolveRun("xjtu", "3_2", "/d").failed_element, FaultType::kCombined);
  EXPECT_EQ(ResolveRun("xjtu", "2_1", "/d").failed_element, FaultType::kInnerRace);
}

TEST(Catalog, FemtoAndImsRuns) {
  const RunSpec f = ResolveRun("femto", "Bearing1_2", "/data");
  EXPECT_EQ(f.expected_snapshots, 871);
  EXPECT_EQ(f.snapshot_interval_s, 10);
  EXPECT_EQ(f.snapshot_length, 2560);
  EXPECT_DOUBLE_EQ(f.condition.shaft_speed_hz, 1800.0 / 60);
  EXPECT_EQ(f.condition.radial_load_n, 4000);
  EXPECT_EQ(f.folder, std::filesystem::path("/data/femto/Learning_set/Bearing1_2"));
  EXPECT_EQ(ResolveRun("femto", "3_3", "/d").expected_snapshots, 352);
  EXPECT_EQ(CatalogRunIds("femto").size(), 17u);
  const RunSpec ims = ResolveRun("ims", "2", "/data");
  EXPECT_EQ(ims.expected_snapshots, 984);
  EXPECT_EQ(ims.failed_element, FaultType::kOuterRace);
  EXPECT_EQ(ims.snapshot_interval_s, 600);
  EXPECT_EQ(ims.snapshot_length, 20480);
  EXPECT_EQ(ims.sample_rate_hz, 20000);
  EXPECT_EQ(ims.bearing.id, "za2115");
  EXPECT_EQ(ResolveRun("ims", "4th_test/txt", "/d").run_id, "3");
}

TEST(Catalog, UnknownRunsAndDatasetsListValidOnes) {
  auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no ConfigError");
  };
  EXPECT_NE(message([] { ResolveRun("xjtu", "2_6", "/d"); }).find("2_5"), std::string::npos);
  EXPECT_NE(message([] { ResolveRun("femto", "Bearing9_9", "/d"); }).find("1_2"),
            std::string::npos);
  EXPECT_NE(message([] { ResolveRun("nasa", "1", "/d"); }).find("xjtu"), std::string::npos);
  EXPECT_NE(message([] { ResolveRun("cwru", "1", "/d"); }).find("ResolveRecord"),
            std::string::npos);
  EXPECT_NE(message([] { ResolveRecord("cwru", "101", "/d"); }).find("130"), std::string::npos);
  EXPECT_NE(message([] { ResolveRecord("paderborn", "N15_M07_F10_KX99_1", "/d"); }).find("KA01"),
            std::string::npos);
}

TEST(Catalog, CwruRecords) {
  const RecordSpec r = ResolveRecord("cwru", "130", "/data");
  EXPECT_EQ(r.fault, FaultType::kOuterRace);
  EXPECT_DOUBLE_EQ(r.fault_size_m, 0.007 * 0.0254);
  EXPECT_EQ(r.sample_rate_hz, 12000);
  EXPECT_EQ(r.channel, "DE");
  EXPECT_EQ(r.bearing.id, "6205");
  EXPECT_DOUBLE_EQ(r.condition.shaft_speed_hz, 1797.0 / 60);
  EXPECT_EQ(r.file, std::filesystem::path("/data/cwru/130.mat"));
  EXPECT_EQ(ResolveRecord("cwru", "97", "/d").sample_rate_hz, 48000);
  EXPECT_EQ(ResolveRecord("cwru", "174", "/d").sample_rate_hz, 48000);
  EXPECT_EQ(ResolveRecord("cwru", "97", "/d").fault, FaultType::kNone);
  EXPECT_DOUBLE_EQ(ResolveRecord("cwru", "237", "/d").condition.shaft_speed_hz, 1730.0 / 60);
  EXPECT_EQ(ResolveRecord("cwru", "3005", "/d").fault, FaultType::kBall);
  // 14 conditions × 4 loads + 8 NTN records + 174 ([CWRU] file tables, cwru/SOURCES.md).
  EXPECT_EQ(CatalogRecordIds("cwru").size(), 14u * 4 + 8 + 1);
}

TEST(Catalog, PaderbornRecords) {
  const RecordSpec ka01 = ResolveRecord("paderborn", "N15_M01_F10_KA01_1", "/data");
  EXPECT_EQ(ka01.fault, FaultType::kOuterRace);  // KA = Außenring = outer ring.
  EXPECT_EQ(ka01.bearing.id, "6203-mtk");
  EXPECT_DOUBLE_EQ(ka01.condition.shaft_speed_hz, 25.0);
  EXPECT_EQ(ka01.condition.radial_load_n, 1000);
  EXPECT_EQ(ka01.sample_rate_hz, 64000);
  EXPECT_EQ(ka01.channel, "vibration_1");
  EXPECT_EQ(ka01.file, std::filesystem::path("/data/paderborn/KA01/N15_M01_F10_KA01_1.mat"));
  EXPECT_EQ(ResolveRecord("paderborn", "N15_M07_F10_KI01_1", "/d").fault, FaultType::kInnerRace);
  EXPECT_EQ(ResolveRecord("paderborn", "N09_M07_F10_KB24_20.mat", "/d").bearing.id, "6203");
  EXPECT_EQ(ResolveRecord("paderborn", "N15_M07_F04_K001_2", "/d").condition.radial_load_n, 400);
  EXPECT_THROW(ResolveRecord("paderborn", "N15_M07_F10_KA01_21", "/d"), ConfigError);
}

// Missing data: DataError with every path looked at and where to download.
TEST(Catalog, MissingDataNamesPathsAndSource) {
  testing::TempDir root;
  const RunSpec run = ResolveRun("xjtu", "2_5", root.path());
  testing::ExpectDataError(
      [&] { RequireRunData(run); },
      {(root.path() / "XJTU-SY/37.5Hz11kN/Bearing2_5").string(),
       (root.path() / "xjtu-sy-excerpt/37.5Hz11kN/Bearing2_5").string(), "Xi'an Jiaotong"});
  const RecordSpec rec = ResolveRecord("cwru", "105", root.path());
  testing::ExpectDataError([&] { RequireRecordData(rec); },
                           {(root.path() / "cwru/105.mat").string(), "engineering.case.edu"});
  // Present data: the first existing candidate wins, and the check passes.
  std::filesystem::create_directories(root.path() / "xjtu-sy-excerpt/37.5Hz11kN/Bearing2_5");
  const RunSpec found = ResolveRun("xjtu", "2_5", root.path());
  EXPECT_EQ(found.folder, root.path() / "xjtu-sy-excerpt/37.5Hz11kN/Bearing2_5");
  EXPECT_NO_THROW(RequireRunData(found));
}

}  // namespace
}  // namespace bt::ingest
