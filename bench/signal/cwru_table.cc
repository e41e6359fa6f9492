// Prints the CWRU diagnosis table of docs/signal.md §7: every record in the data root's cwru/
// folder, its own channel, the one band rule (ComputeFaultEnvelope) and DiagnoseFaultFamily.
// Usage: signal_cwru_table [DATA_ROOT]
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "common/data_root.h"
#include "ingest/catalog.h"
#include "ingest/read_recording.h"
#include "signal/fault_bands.h"
#include "signal/features.h"
#include "signal/time_stats.h"

int main(int argc, char** argv) {
  namespace sig = bt::signal;
  const auto root =
      bt::ResolveDataRoot(argc > 1 ? std::optional<std::filesystem::path>(argv[1]) : std::nullopt);
  if (!root) {
    std::fprintf(stderr, "no data root: %s\n", bt::DataRootHelp().c_str());
    return 3;
  }
  std::printf(
      "| record | label | fs (kHz) | rpm | kurtosis | band (Hz) | level | BPFO h1..3 SNR | "
      "BPFI h1..3 SNR | 2xBSF h1..3 SNR | FTF h1..3 SNR | strongest line (Hz) | diagnosis |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& id : bt::ingest::CatalogRecordIds("cwru")) {
    try {
      const bt::ingest::RecordSpec spec = bt::ingest::ResolveRecord("cwru", id, *root);
      if (!std::filesystem::exists(spec.file)) continue;
      bt::ingest::ReadOptions ro;
      ro.channel = spec.channel;
      const bt::ingest::Recording rec = bt::ingest::ReadRecording(spec.file, spec.format, ro);
      const std::vector<double>& x = rec.channels.at(0).samples;
      const sig::FaultFrequencies f =
          sig::ComputeFaultFrequencies(spec.bearing, rec.condition.shaft_speed_hz);
      const sig::EnvelopeSpectrum s =
          sig::ComputeFaultEnvelope(x, rec.sample_rate_hz, f.bpfi_hz, sig::FeatureOptions{});
      const sig::Diagnosis d = sig::DiagnoseFaultFamily(s, f);
      std::size_t k = 0;
      for (std::size_t j = 1; j < s.size(); ++j) {
        if (s.frequency_hz[j] < 0.8 * f.ftf_hz || s.frequency_hz[j] > 1.2 * f.bpfi_hz) continue;
        if (k == 0 || s.amplitude[j] > s.amplitude[k]) k = j;
      }
      std::string snrs[4];
      for (std::size_t i = 0; i < d.families.size(); ++i) {
        for (const sig::HarmonicMetrics& h : d.families[i].metrics.harmonics) {
          char b[16];
          std::snprintf(b, sizeof b, "%.1f", h.line.snr);
          snrs[i] += (snrs[i].empty() ? "" : " / ") + std::string(b);
        }
      }
      std::printf(
          "| %s | %s %.3f in | %.0f | %.0f | %.2f | %.0f–%.0f | %.3g | %s | %s | %s | %s | %.1f | "
          "%s |\n",
          id.c_str(), bt::ingest::FaultTypeName(spec.fault), spec.fault_size_m / 0.0254,
          rec.sample_rate_hz / 1000, rec.condition.shaft_speed_hz * 60,
          sig::ComputeTimeStats(x).kurtosis, s.band_low_hz, s.band_high_hz, s.band_level,
          snrs[0].c_str(), snrs[1].c_str(), snrs[2].c_str(), snrs[3].c_str(), s.frequency_hz[k],
          d.DominantName().c_str());
    } catch (const std::exception& e) {
      std::printf("| %s | error: %s |\n", id.c_str(), e.what());
    }
  }
  return 0;
}
