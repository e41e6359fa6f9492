file(GLOB BT_CALIBRATE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cc)
# The published schema is compiled in, so that loaders check files against the document itself.
set(_bt_schema ${CMAKE_SOURCE_DIR}/docs/calibration.schema.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_bt_schema})
file(READ ${_bt_schema} BT_SCHEMA_TEXT)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/schema_text.cc
     CONTENT "// Generated from docs/calibration.schema.json. Do not edit.\n#include \"calibrate/internal/schema_text.h\"\nnamespace bt::calibrate::internal {\nconst char kCalibrationSchemaText[] = R\"bt_schema(@BT_SCHEMA_TEXT@)bt_schema\";\n}\n" @ONLY)
bt_library(calibrate SOURCES ${BT_CALIBRATE_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/schema_text.cc
           DEPS bt_fit bt_identify bt_twin bt_signal bt_ingest bt_common nlohmann_json::nlohmann_json Threads::Threads)
