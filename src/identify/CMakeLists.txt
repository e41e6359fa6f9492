bt_library(identify SOURCES identify_structure.cc
           DEPS bt_twin bt_signal bt_ingest bt_common nlohmann_json::nlohmann_json)
