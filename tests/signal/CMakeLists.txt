bt_test(signal_test
  SOURCES
    time_stats_test.cc
    fault_frequencies_test.cc
    spectrum_test.cc
    envelope_test.cc
    kurtogram_test.cc
    fault_bands_test.cc
    features_test.cc
  DEPS bt_signal)

# Real CWRU records (skipped when the data root or a file is missing).
bt_test(signal_cwru_test SOURCES cwru_test.cc DEPS bt_signal bt_ingest LABEL data)

bt_test(signal_freqs_cli_test SOURCES freqs_cli_test.cc DEPS nlohmann_json::nlohmann_json LABEL cli)
if(TARGET freqs)
  add_dependencies(signal_freqs_cli_test freqs)
endif()
