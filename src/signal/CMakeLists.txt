bt_library(signal
  SOURCES
    time_stats.cc
    fault_frequencies.cc
    spectrum.cc
    envelope.cc
    kurtogram.cc
    fault_bands.cc
    features.cc
    feature_json.cc
    features_job.cc
    internal/fftw.cc
    internal/spectrum_util.cc
  DEPS bt_ingest PkgConfig::FFTW3 Eigen3::Eigen nlohmann_json::nlohmann_json)
