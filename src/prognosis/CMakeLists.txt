file(GLOB BT_PROGNOSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
bt_library(prognosis SOURCES ${BT_PROGNOSIS_SOURCES}
           DEPS bt_calibrate bt_fit bt_signal bt_ingest bt_common nlohmann_json::nlohmann_json)
