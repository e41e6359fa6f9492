# The ecosystem around the libraries: --version on every CLI, the installed C++ package, the
# Python module and the HTML reports (docs/python.md, docs/install.md).

# BT_APP_NAMES: the CLIs, one per apps/<name>/CMakeLists.txt.
set(_bt_apps "")
foreach(dir ${_app_dirs})
  if(EXISTS ${dir}/CMakeLists.txt)
    get_filename_component(_name ${dir} NAME)
    list(APPEND _bt_apps ${_name})
  endif()
endforeach()
string(REPLACE ";" "," _bt_app_names "${_bt_apps}")
bt_test(version_cli_test SOURCES version_cli_test.cc DEPS bt_common LABEL cli)
target_compile_definitions(version_cli_test PRIVATE BT_APP_NAMES="${_bt_app_names}"
                           BT_PROJECT_VERSION="${PROJECT_VERSION}")
add_dependencies(version_cli_test ${_bt_apps})

bt_test(html_report_unit_test SOURCES html_report_unit_test.cc DEPS bt_common LABEL common)

# Sanitized builds leave these out (docs/install.md, docs/python.md): the Python extension cannot
# load into an uninstrumented interpreter, and the install and browser checks test packaging
# and rendering, not memory safety; under ASan they would only cost CI time.
if(NOT BT_SANITIZE)
  # The installed package: about 30 s (one install, two small consumer builds).
  if(TARGET _bearingtwin)
    set(_with_module 1)
  else()
    set(_with_module 0)
  endif()
  add_test(NAME install_package
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR}
                   ${CMAKE_SOURCE_DIR} ${CMAKE_COMMAND} ${BT_PYTHON} ${_with_module})
  set_tests_properties(install_package PROPERTIES LABELS install TIMEOUT 300)

  if(TARGET _bearingtwin)
    add_test(NAME python_module
             COMMAND ${BT_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/tests/python)
    set_tests_properties(python_module PROPERTIES LABELS python TIMEOUT 300 ENVIRONMENT
        "PYTHONPATH=${BT_PYTHON_DIR};PYTHONDONTWRITEBYTECODE=1;BT_BIN_DIR=${CMAKE_BINARY_DIR}/bin")
  endif()

  # calibrate, update and size reports in headless Chromium: about 40 s (three reports, four
  # browser runs in parallel). Exit 77 = skipped (no chromium, or no data).
  add_test(NAME html_report_browser
           COMMAND ${BT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/html_report_test.py ${CMAKE_BINARY_DIR}/bin
                   ${CMAKE_BINARY_DIR}/html-report-test ${CMAKE_SOURCE_DIR}/../shared/datasets)
  set_tests_properties(html_report_browser PROPERTIES LABELS browser TIMEOUT 300 SKIP_RETURN_CODE 77)
endif()
