#include "signal/kurtogram.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/error.h"
#include "signal/time_stats.h"
#include "synthetic.h"

namespace bt::signal {
namespace {

// fir1 against an independent implementation: scipy.signal.firwin(17, 0.4) and
// firwin(25, 0.4·2/3) (Hamming window, unit DC gain), scipy 1.10.1, printed to 17 digits.
TEST(Fir1Test, MatchesScipyFirwin) {
  const double h16[] = {-1.8725211670902768e-03, 3.0766971316153829e-03,  1.0843204057061977e-02,
                        -5.6798812653624764e-18, -4.0902339055576796e-02, -4.4692984361066959e-02,
                        8.1011737060229752e-02,  2.9237130872031336e-01,  4.0032979522902717e-01};
  const std::vector<double> h = Fir1(16, 0.4);
  ASSERT_EQ(h.size(), 17u);
  for (int i = 0; i <= 8; ++i) {
    EXPECT_NEAR(h[i], h16[i], 1e-15) << i;
    EXPECT_NEAR(h[16 - i], h16[i], 1e-15) << i;  // symmetric (linear phase)
  }
  const double h24[] = {-0.00124723635265198, 0.00057557514998349,  0.00390393027050074,
                        0.00722236870636084,  0.00501656381365187,  -0.00778502717654269,
                        -0.0272439559430372,  -0.03633329467652856, -0.01273887213464185,
                        0.05395975502376291,  0.14851850968010538,  0.23282718978692224,
                        0.2666489877042295};
  const std::vector<double> g = Fir1(24, 0.4 * 2.0 / 3.0);
  ASSERT_EQ(g.size(), 25u);
  for (int i = 0; i <= 12; ++i) EXPECT_NEAR(g[i], h24[i], 1e-15) << i;
  double sum = 0;
  for (double v : g) sum += v;
  EXPECT_NEAR(sum, 1.0, 1e-14);
}

// The 1/3-binary layout: levels 0, 1, 1.585, 2, 2.585, …, L with 1, 2, 3, 4, 6, 8, … bands of
// width fs/2^(level+1), each row tiling [0, fs/2].
TEST(KurtogramTest, RowLayout) {
  const std::vector<double> x = testing::WhiteNoise(1 << 13, 1.0, 3);  // log2 N − 7 = 6
  const Kurtogram kg = FastKurtogram(x, 8000.0);
  EXPECT_EQ(kg.max_level, 6);
  ASSERT_EQ(kg.rows.size(), 12u);
  const std::size_t bands[] = {1, 2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64};
  for (std::size_t r = 0; r < kg.rows.size(); ++r) {
    const KurtogramRow& row = kg.rows[r];
    EXPECT_EQ(row.kurtosis.size(), bands[r]) << "row " << r;
    EXPECT_NEAR(row.bandwidth_hz * double(row.kurtosis.size()), 4000.0, 1e-9) << "row " << r;
    const double expected_level =
        r == 0 ? 0.0 : (r % 2 == 1 ? (r + 1) / 2 : r / 2 + std::log2(3.0) - 1);
    EXPECT_NEAR(row.level, expected_level, 1e-12) << "row " << r;
    for (double k : row.kurtosis) EXPECT_GE(k, 0.0);
  }
}

// Level 0 is the whole real signal: its value is the Pearson kurtosis − 3 (clipped at 0).
TEST(KurtogramTest, LevelZeroIsExcessKurtosis) {
  testing::ImpactTrain p;
  p.noise_sigma = 0.5;
  const std::vector<double> x = testing::MakeImpacts(p);
  const Kurtogram kg = FastKurtogram(x, p.fs_hz);
  EXPECT_NEAR(kg.rows[0].kurtosis[0], ComputeTimeStats(x).kurtosis - 3.0, 1e-9);
}

// White noise plus impacts that ring a resonance at 2.5, 6 or 8.3 kHz (fs = 20 kHz): the best band
// contains the resonance, and it is narrower than the full band (the noise outside is rejected).
TEST(KurtogramTest, BestBandContainsTheResonance) {
  for (double resonance : {2500.0, 6000.0, 8300.0}) {
    testing::ImpactTrain p;
    p.fs_hz = 20000;
    p.n = 1 << 16;
    p.rate_hz = 61.0;
    p.resonance_hz = resonance;
    p.damping_ratio = 0.05;  // each ring-down dies (e^-8) before the next impact
    p.amplitude = 1.0;
    p.noise_sigma = 0.2;  // noise power 0.04 against ~0.008 of impacts
    p.jitter = 0.01;
    const std::vector<double> x = testing::MakeImpacts(p);
    const Kurtogram kg = FastKurtogram(x, p.fs_hz);
    EXPECT_LE(kg.best_low_hz(), resonance) << "resonance " << resonance;
    EXPECT_GE(kg.best_high_hz(), resonance) << "resonance " << resonance;
    EXPECT_GT(kg.best_level, 0.0);
    EXPECT_GT(kg.best_kurtosis, kg.rows[0].kurtosis[0]);
  }
}

// min_bandwidth_hz restricts the choice of the best band but not the table.
TEST(KurtogramTest, MinBandwidthRestrictsBestBand) {
  testing::ImpactTrain p;
  p.fs_hz = 20000;
  p.n = 1 << 15;
  p.resonance_hz = 6000;
  p.damping_ratio = 0.01;
  p.noise_sigma = 0.5;
  const std::vector<double> x = testing::MakeImpacts(p);
  KurtogramOptions o;
  o.min_bandwidth_hz = 2000;
  const Kurtogram kg = FastKurtogram(x, p.fs_hz, o);
  EXPECT_GE(kg.best_bandwidth_hz, 2000.0);
  EXPECT_EQ(kg.rows.size(), 2u * kg.max_level);
}

TEST(KurtogramTest, RejectsShortSignalsAndBadOptions) {
  EXPECT_THROW(FastKurtogram(std::vector<double>(255, 1.0), 1000.0), DataError);
  const std::vector<double> x = testing::WhiteNoise(1024, 1.0, 1);  // auto level 3
  KurtogramOptions o;
  o.max_level = 4;
  EXPECT_THROW(FastKurtogram(x, 1000.0, o), ConfigError);
  o.max_level = -1;
  EXPECT_THROW(o.Validate(), ConfigError);
  EXPECT_THROW(Fir1(16, 1.2), ConfigError);
}

}  // namespace
}  // namespace bt::signal
