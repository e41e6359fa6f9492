# Hardening tests (issue 7, docs/reliability.md): the bad-input corpus through the library and
# the CLIs, crash-safe exports under SIGKILL, and the input limits.
set(BT_HARDENING_DEPS bt_ingest bt_twin PkgConfig::MATIO nlohmann_json::nlohmann_json)
set(BT_HARDENING_DEFS "")
# calibrate is written in parallel; its checks switch on once the library exists.
if(TARGET bt_calibrate AND EXISTS ${CMAKE_SOURCE_DIR}/src/calibrate/calibration_json.h)
  list(APPEND BT_HARDENING_DEPS bt_calibrate)
  set(BT_HARDENING_DEFS BT_HAVE_CALIBRATE=1)
endif()

bt_test(hardening_bad_input_test SOURCES bad_input_corpus_test.cc DEPS ${BT_HARDENING_DEPS} LABEL hardening)
bt_test(hardening_crash_safe_test SOURCES crash_safe_export_test.cc DEPS ${BT_HARDENING_DEPS} LABEL hardening)
bt_test(hardening_limits_test SOURCES limits_test.cc DEPS bt_ingest PkgConfig::MATIO LABEL hardening)
foreach(t hardening_bad_input_test hardening_crash_safe_test)
  target_compile_definitions(${t} PRIVATE ${BT_HARDENING_DEFS})
endforeach()
# The CLI tests run the tools of this build: make sure they are built first (when they exist).
foreach(app features calibrate generate simulate)
  if(TARGET ${app})
    add_dependencies(hardening_bad_input_test ${app})
    add_dependencies(hardening_crash_safe_test ${app})
  endif()
endforeach()
