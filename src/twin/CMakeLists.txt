file(GLOB BT_TWIN_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/framework/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/components/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cc)
set(BT_TWIN_DEPS bt_ingest Eigen3::Eigen nlohmann_json::nlohmann_json
    SUNDIALS::cvode SUNDIALS::nvecserial PkgConfig::FFTW3)
# signal may be configured later than twin during bring-up; link it only once it exists.
if(TARGET bt_signal)
  list(PREPEND BT_TWIN_DEPS bt_signal)
endif()
bt_library(twin SOURCES ${BT_TWIN_SOURCES} DEPS ${BT_TWIN_DEPS})
