// Structure identification: the structural resonance, its damping, the noise floor and the
// sensor gain of a measured record, written into the twin's parameters (docs/identify.md).
//
// Sits after twin in the data flow: it reads a measured signal (signal) and fills
// TwinParameters (twin); calibrate, size and update call it before they compare twin and
// measurement.
#pragma once

#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "twin/twin_parameters.h"

namespace bt::identify {

struct StructureOptions {
  /// Welch segment length [samples] of the power spectrum (Hann, 50% overlap); cut to the
  /// largest power of two that fits the record.
  long psd_segment_samples = 2048;
  /// Spacing of the fault lines that sit on the resonance [Hz] (the highest fault fundamental
  /// the record may hold). The spectrum is smoothed over 2× this, so that the resonance is
  /// measured as the envelope of the line comb, not as its highest line. 0 = no smoothing.
  double line_spacing_hz = 0.0;
  /// The lowest frequency searched for the resonance and the narrowest resonance band: a band
  /// that holds the fault lines' SES (caller: (num_harmonics + 1) × the highest fundamental).
  double min_band_hz = 0.0;
  /// Damping ratios searched (log grid).
  double min_damping_ratio = 0.005;
  double max_damping_ratio = 0.3;
  /// The resonance counts as identified when the fitted peak stands at least this far above
  /// the white floor (power ratio; 4 = 6 dB) and not on the edge of its search range.
  double min_peak_to_floor = 4.0;
  void Validate() const;
};

/// What was identified. Frequencies in Hz, accelerations in the record's unit (g).
struct IdentifiedStructure {
  double resonance_hz = 0.0;       ///< Centre of the SDOF fit to the smoothed power spectrum.
  double damping_ratio = 0.0;      ///< ζ of that fit (half-power width = 2ζ·f0).
  double half_power_low_hz = 0.0;  ///< f0·(1 − ζ), f0·(1 + ζ): the −3 dB band of the fit.
  double half_power_high_hz = 0.0;
  /// The resonance band, where twin and measurement are compared: ±2 half-power widths
  /// around the resonance, at least min_band_hz wide.
  double band_low_hz = 0.0;
  double band_high_hz = 0.0;
  double band_energy_share = 0.0;  ///< Share of the record's power inside the resonance band.
  double kurtogram_low_hz = 0.0;   ///< The fast kurtogram's best band (reported, not used).
  double kurtogram_high_hz = 0.0;
  double kurtogram_kurtosis = 0.0;      ///< Its kurt2.
  double noise_std_g = 0.0;             ///< White floor: σ² = median one-sided PSD × fs/2.
  double gain = 1.0;                    ///< Sensor gain written into the twin.
  std::string gain_method = "assumed";  ///< "assumed" (1) or "level match".
  /// The fit's centre lies on the edge of its frequency range, or ζ on a bound of its range.
  bool resonance_at_search_edge = false;
  double peak_to_floor = 0.0;  ///< Fitted PSD at the resonance / white floor.
  /// peak_to_floor >= min_peak_to_floor and not at the search edge: the record shows a
  /// resonance. Otherwise the numbers are the best fit to a spectrum without a clear one.
  bool identified = false;
  double sample_rate_hz = 0.0;
};

/// Identifies the structure of one channel. Throws DataError for a record too short for the
/// kurtogram (256 samples) or not finite, ConfigError for bad options or fs_hz.
IdentifiedStructure IdentifyStructure(std::span<const double> x, double fs_hz,
                                      const StructureOptions& options);

/// Welch power spectral density (one-sided, unit²/Hz) on the grid k·fs/segment, and the
/// segment length actually used.
struct PowerSpectrum {
  std::vector<double> frequency_hz;
  std::vector<double> psd;
  long segment_samples = 0;
};
PowerSpectrum WelchPsd(std::span<const double> x, double fs_hz, long segment_samples);

/// Share of the power of x in each band [edges[i], edges[i+1]) (Hz, increasing).
std::vector<double> BandEnergyShares(std::span<const double> x, double fs_hz,
                                     const std::vector<double>& edges_hz);

/// Level match in [low_hz, high_hz]: the gain g with g²·P_twin = P_measured − P_noise, where
/// P are band powers and P_noise that of a white floor of std noise_std (0 when the measured
/// band holds no more than noise). `twin` is a noiseless twin record of the same condition.
double MatchBandGain(std::span<const double> twin, std::span<const double> measured, double fs_hz,
                     double low_hz, double high_hz, double noise_std);

/// Writes the identified structure into p: structure.resonator_frequency_hz and
/// resonator_damping_ratio such that the twin's pedestal–resonator mode has the identified
/// frequency and damping; noise.gaussian_std_g = σ / gain (white only); sensor.gain.
/// ConfigError if the resonance is not inside (pedestal mode, fs/2).
void ApplyStructure(const IdentifiedStructure& s, twin::TwinParameters* p);

/// The identified structure as JSON (the "structure" object of the calibration and size files)
/// and back; the reader throws DataError naming `source` and the key.
nlohmann::json StructureToJson(const IdentifiedStructure& s);
IdentifiedStructure StructureFromJson(const nlohmann::json& j, const std::string& source);

}  // namespace bt::identify
