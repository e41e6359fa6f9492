bt_library(update
  SOURCES
    residual.cc
    effects.cc
    update.cc
    report.cc
    close_loop.cc
    job.cc
    internal/evaluator.cc
    internal/search.cc
  DEPS bt_calibrate bt_twin bt_signal bt_ingest bt_fit bt_common NLopt::nlopt Ceres::ceres
       nlohmann_json::nlohmann_json)
