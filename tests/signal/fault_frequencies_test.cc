#include "signal/fault_frequencies.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "common/error.h"

namespace bt::signal {
namespace {

ingest::BearingGeometry Geometry(double d_mm, double pitch_mm, int n, double angle_deg = 0.0) {
  ingest::BearingGeometry g;
  g.ball_diameter_m = d_mm * 1e-3;
  g.pitch_diameter_m = pitch_mm * 1e-3;
  g.num_balls = n;
  g.contact_angle_rad = angle_deg * std::numbers::pi / 180.0;
  return g;
}

// Seed paper Table 3: 6203 (6.75 / 28.55 mm, 8 balls) at 1500 rpm. The paper truncates
// (76.357 is printed as 76.35), so its values are met within 0.01 Hz; the exact values
// (docs/signal.md §2.1) within 1e-3 Hz. Its "BSF" is the spin frequency.
TEST(FaultFrequenciesTest, SeedPaperTable3For6203) {
  const FaultFrequencies f = ComputeFaultFrequencies(Geometry(6.75, 28.55, 8), 1500.0 / 60.0);
  EXPECT_NEAR(f.bpfo_hz, 76.35, 0.01);
  EXPECT_NEAR(f.bpfi_hz, 123.64, 0.01);
  EXPECT_NEAR(f.bsf_spin_hz, 49.92, 0.01);
  EXPECT_NEAR(f.ftf_hz, 9.54, 0.01);
  EXPECT_NEAR(f.bpfo_hz, 76.357, 1e-3);
  EXPECT_NEAR(f.bpfi_hz, 123.643, 1e-3);
  EXPECT_NEAR(f.bsf_spin_hz, 49.915, 1e-3);
  EXPECT_NEAR(f.ftf_hz, 9.5447, 1e-4);
  EXPECT_NEAR(f.bsf_2x_hz, 2 * 49.915, 2e-3);
}

// CWRU's published multipliers for the 6205 drive-end bearing, to their significant figures
// (±half a unit in the last digit). FTF is the exception: CWRU lists 0.39828, but its own
// BPFO 3.5848 = 9·FTF gives 0.39831, and so does the [CWRU] geometry (docs/signal.md §2.1). The
// listed FTF is therefore met only to 4 significant figures (±5e-5).
TEST(FaultFrequenciesTest, CwruDriveEndMultipliers) {
  const FaultOrders o = ComputeFaultOrders(Geometry(7.94, 39.04, 9));
  EXPECT_NEAR(o.bpfo, 3.5848, 5e-5);
  EXPECT_NEAR(o.bpfi, 5.4152, 5e-5);
  EXPECT_NEAR(o.bsf_2x, 4.7135, 5e-5);
  EXPECT_NEAR(o.ftf, 0.39828, 5e-5);
  EXPECT_NEAR(o.ftf, 3.5848 / 9.0, 5e-6);
}

// BPFO + BPFI = n·f_r and BPFO = n·FTF hold for any geometry ([SmithRandall2015], p. 3).
TEST(FaultFrequenciesTest, KinematicIdentities) {
  // Rexnord ZA-2115 in its published inches: d = 0.331 in, D = 2.815 in, 15.17°.
  const FaultFrequencies f =
      ComputeFaultFrequencies(Geometry(0.331 * 25.4, 2.815 * 25.4, 16, 15.17), 2000.0 / 60.0);
  EXPECT_NEAR(f.bpfo_hz + f.bpfi_hz, 16 * f.shaft_speed_hz, 1e-9);
  EXPECT_NEAR(f.bpfo_hz, 16 * f.ftf_hz, 1e-9);
  EXPECT_NEAR(f.bsf_2x_hz, 2 * f.bsf_spin_hz, 1e-12);
  // IMS ZA-2115 at 2000 rpm ([Qiu2006] geometry, docs/signal.md §2.1): FTF 14.78, BPFO 236.40,
  // BPFI 296.93, BSF 139.92.
  EXPECT_NEAR(f.ftf_hz, 14.78, 0.005);
  EXPECT_NEAR(f.bpfo_hz, 236.40, 0.005);
  EXPECT_NEAR(f.bpfi_hz, 296.93, 0.005);
  EXPECT_NEAR(f.bsf_spin_hz, 139.92, 0.005);
}

TEST(FaultFrequenciesTest, RejectsBadInput) {
  EXPECT_THROW(ComputeFaultFrequencies(Geometry(6.75, 28.55, 8), 0.0), ConfigError);
  EXPECT_THROW(ComputeFaultFrequencies(Geometry(6.75, 28.55, 8), std::nan("")), ConfigError);
  EXPECT_THROW(ComputeFaultOrders(Geometry(30, 28.55, 8)), ConfigError);
  EXPECT_THROW(ComputeFaultOrders(Geometry(6.75, 28.55, 2)), ConfigError);
}

}  // namespace
}  // namespace bt::signal
