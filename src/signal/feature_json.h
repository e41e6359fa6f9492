// FeatureRow as JSON and as a fixed-order text table (the `features` CLI).
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "signal/features.h"

namespace bt::signal {

/// Flat object with the keys of FeatureColumns(); NaN becomes null.
nlohmann::json ToJson(const FeatureRow& row);

/// Column names, in table order: source, channel, time_s, shaft_speed_hz, the TimeStats fields
/// (mean, std_dev, rms, peak, peak_to_peak, crest_factor, kurtosis, skewness, shape_factor,
/// impulse_factor, margin_factor), then <family>_peak_hz, <family>_peak_amp, <family>_snr for
/// ftf, bpfo, bpfi, bsf (2×BSF), then band_low_hz, band_high_hz.
const std::vector<std::string>& FeatureColumns();

/// The row's values in FeatureColumns() order; numbers as "%.10g", NaN as "nan".
std::vector<std::string> FeatureValues(const FeatureRow& row);

}  // namespace bt::signal
