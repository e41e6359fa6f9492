bt_library(common SOURCES error.cc atomic_file.cc provenance.cc data_root.cc progress.cc svg_plot.cc
           html_report.cc json_schema.cc validate.cc parallel.cc robust_stats.cc
           DEPS nlohmann_json::nlohmann_json Threads::Threads)
set_source_files_properties(provenance.cc PROPERTIES COMPILE_DEFINITIONS
    "BT_VERSION=\"${PROJECT_VERSION}\";BT_GIT_COMMIT=\"${BT_GIT_COMMIT}\"")
set_source_files_properties(data_root.cc PROPERTIES COMPILE_DEFINITIONS
    "BT_SOURCE_DIR_DEFINE=\"${CMAKE_SOURCE_DIR}\"")
