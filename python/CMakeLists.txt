# The Python module `bearingtwin` (docs/python.md): a package folder build/python/bearingtwin/
# with the pybind11 extension _bearingtwin and __init__.py, importable with
# PYTHONPATH=build/python and installed by `cmake --install` into the interpreter's
# site-packages layout under the prefix.
#
# The interpreter is Debian's /usr/bin/python3 (numpy, scipy and pybind11 come from Debian
# packages), not whichever python3 is first on PATH: set BT_PYTHON to use another.
if(BT_SANITIZE)
  message(STATUS "bearingtwin: no Python module in a sanitized build (docs/python.md)")
  return()
endif()
set(BT_PYTHON /usr/bin/python3 CACHE FILEPATH "Python interpreter the module is built for")
if(NOT EXISTS ${BT_PYTHON})
  message(STATUS "bearingtwin: ${BT_PYTHON} not found; no Python module")
  return()
endif()
set(Python_EXECUTABLE ${BT_PYTHON})
set(PYBIND11_FINDPYTHON ON)
find_package(Python COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG)
if(NOT pybind11_FOUND OR NOT Python_FOUND)
  message(STATUS "bearingtwin: pybind11 or the Python headers not found (scripts/setup.sh); no Python module")
  return()
endif()

set(BT_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "Folder to put on PYTHONPATH")
pybind11_add_module(_bearingtwin MODULE bearingtwin_module.cc)
target_link_libraries(_bearingtwin PRIVATE bt_update bt_calibrate bt_twin bt_signal bt_ingest bt_common)
set_target_properties(_bearingtwin PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${BT_PYTHON_DIR}/bearingtwin)
# __init__.py beside the extension, refreshed when it changes.
add_custom_command(OUTPUT ${BT_PYTHON_DIR}/bearingtwin/__init__.py
                   COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/bearingtwin/__init__.py
                           ${BT_PYTHON_DIR}/bearingtwin/__init__.py
                   DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bearingtwin/__init__.py)
add_custom_target(bearingtwin_python ALL DEPENDS ${BT_PYTHON_DIR}/bearingtwin/__init__.py _bearingtwin)

# <prefix>/lib/python3.X/dist-packages on Debian (on sys.path of /usr/bin/python3 for the default
# prefix /usr/local), site-packages elsewhere. Another prefix needs PYTHONPATH (docs/python.md).
execute_process(COMMAND ${Python_EXECUTABLE} -c
    "import sys, sysconfig; print('lib/python%d.%d/%s' % (sys.version_info[0], sys.version_info[1], 'dist-packages' if 'deb_system' in sysconfig.get_scheme_names() else 'site-packages'))"
    OUTPUT_VARIABLE BT_PYTHON_INSTALL_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
set(BT_PYTHON_INSTALL_DIR ${BT_PYTHON_INSTALL_DIR} CACHE INTERNAL "Python package folder under the prefix")
install(TARGETS _bearingtwin LIBRARY DESTINATION ${BT_PYTHON_INSTALL_DIR}/bearingtwin)
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/bearingtwin/__init__.py
        DESTINATION ${BT_PYTHON_INSTALL_DIR}/bearingtwin)
