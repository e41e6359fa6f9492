// UpdateOptions::jobs (issue 13 item 2): the twins of an evaluation, the candidates of a
// ranking and the bootstrap records run on several threads, and the result must be the same,
// byte for byte, for every thread count.
#include <gtest/gtest.h>

#include <string>

#include "common/error.h"
#include "twin/simulate.h"
#include "update/halves.h"
#include "update/report.h"
#include "update/update.h"

namespace bt::update {
namespace {

// A short twin-made record with a hidden +0.5% speed, and options cut down so that one
// step (ranking, refit, intervals, bootstrap) takes a few seconds.
UpdateResult RunWithJobs(int jobs) {
  twin::TwinParameters declared = twin::DefaultTwinParameters("6205");
  declared.defect.location = twin::DefectLocation::kOuterRace;
  declared.operating.shaft_speed_hz = 1797.0 / 60.0;
  declared.structure.resonator_frequency_hz = 3000.0;
  declared.effects.unbalance_kg_m = 2e-4;
  twin::TwinParameters truth = declared;
  truth.operating.shaft_speed_hz *= 1.005;
  twin::SimOptions so;
  so.duration_s = 1.0;
  so.fs_hz = 12000;
  so.seed = 101;
  const ingest::Recording rec = twin::Simulate(truth, so);
  const std::vector<double>& x = rec.channels[rec.ChannelIndex("vertical")].samples;
  const UpdateProblem problem =
      testing::FitFirstHalfHoldOutSecond(x, so.fs_hz, declared, Family::kBpfo);
  UpdateOptions o;
  o.seed = 7;
  o.twin_duration_s = 0.3;
  o.twin_replicates = 3;
  o.ranking_replicates = 2;
  o.ranking_evaluations = 4;
  o.refit_evaluations = 4;
  o.profile_evaluations = 2;
  o.bootstrap_replicates = 3;
  o.bootstrap_evaluations = 3;
  o.max_steps = 1;
  o.jobs = jobs;
  return RunUpdate(problem, o, Progress(true));
}

TEST(UpdateThreads, ResultIsTheSameForEveryThreadCount) {
  const UpdateResult one = RunWithJobs(1);
  const std::string serial = ToJson(one, Provenance{}).dump();
  // The step must have run for the comparison to cover the threaded ranking and bootstrap.
  ASSERT_FALSE(one.steps.empty()) << one.verdict;
  EXPECT_GT(one.simulations, 20);
  for (int jobs : {2, 3}) {
    const UpdateResult r = RunWithJobs(jobs);
    EXPECT_EQ(ToJson(r, Provenance{}).dump(), serial) << "jobs = " << jobs;
    EXPECT_EQ(r.simulations, one.simulations) << "jobs = " << jobs;
  }
}

TEST(UpdateThreads, NegativeJobsAreRefused) {
  UpdateOptions o;
  o.jobs = -1;
  EXPECT_THROW(o.Validate(), ConfigError);
}

}  // namespace
}  // namespace bt::update
