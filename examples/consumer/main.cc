// Simulates a 6205 with an outer-race spall and finds its BPFO line in the envelope spectrum,
// using only the installed bearingtwin package. Prints "bpfo_hz <kinematic> <measured>".
#include <cstdio>

#include "ingest/catalog.h"
#include "signal/fault_frequencies.h"
#include "signal/features.h"
#include "twin/simulate.h"

int main() {
  bt::twin::TwinParameters p = bt::twin::DefaultTwinParameters("6205");
  p.operating.shaft_speed_hz = 1797.0 / 60.0;
  p.defect.location = bt::twin::DefectLocation::kOuterRace;
  p.defect.width_m = 0.5e-3;
  bt::twin::SimOptions sim;
  sim.duration_s = 0.5;
  bt::ingest::Recording rec = bt::twin::Simulate(p, sim);
  rec.bearing = bt::ingest::CatalogBearing("6205");  // From the catalog embedded in the library.
  const auto f = bt::signal::ComputeFaultFrequencies(rec.bearing, p.operating.shaft_speed_hz);
  const auto rows = bt::signal::ExtractFeatures(rec, bt::signal::FeatureOptions{});
  std::printf("bpfo_hz %.6f %.6f\n", f.bpfo_hz, rows.at(1).bpfo.peak_hz);  // Row 1: vertical.
  return 0;
}
