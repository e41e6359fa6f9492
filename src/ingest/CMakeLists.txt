file(GLOB BT_INGEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cc)
bt_library(ingest SOURCES ${BT_INGEST_SOURCES} DEPS bt_common PkgConfig::MATIO ZLIB::ZLIB nlohmann_json::nlohmann_json)
include(${CMAKE_CURRENT_SOURCE_DIR}/catalog.cmake)
