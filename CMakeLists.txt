cmake_minimum_required(VERSION 3.25)
project(bearingtwin VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BT_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(BT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BT_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
# GCC 12 reports -Wrestrict false positives inside libstdc++ string concatenation (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-restrict)
endif()
if(BT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(SUNDIALS REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)

# Provenance: the commit is read at build time so that exported results name the code that
# produced them (docs/provenance.md).
execute_process(COMMAND git rev-parse HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE BT_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE _git_rc)
if(NOT _git_rc EQUAL 0 OR BT_GIT_COMMIT STREQUAL "")
  set(BT_GIT_COMMIT "unknown")
endif()
execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE _git_dirty OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT _git_dirty STREQUAL "")
  set(BT_GIT_COMMIT "${BT_GIT_COMMIT}-dirty")
endif()

# bt_library(NAME module SOURCES ... DEPS ...): one library per src/<module>.
# Installed as libbearingtwin_<module>.a and exported as bearingtwin::<module> (cmake/install.cmake);
# bearingtwin::<module> is also an alias in the build. Position-independent, because the Python
# module (python/) links them into a shared object.
function(bt_library name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  add_library(bt_${name} STATIC ${A_SOURCES})
  add_library(bearingtwin::${name} ALIAS bt_${name})
  target_include_directories(bt_${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/src>
                                               $<INSTALL_INTERFACE:include/bearingtwin>)
  target_link_libraries(bt_${name} PUBLIC ${A_DEPS})
  target_compile_features(bt_${name} PUBLIC cxx_std_20)
  set_target_properties(bt_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${name}
                                              OUTPUT_NAME bearingtwin_${name})
  set_property(GLOBAL APPEND PROPERTY BT_LIBRARIES bt_${name})
endfunction()

# bt_test(NAME SOURCES ... DEPS ... [LABEL l] [TIMEOUT s]): one GoogleTest executable registered
# with ctest. One label only: gtest_discover_tests passes PROPERTIES through a command line that
# splits a label list into key-value pairs, so a second label would silently become a bogus
# property. Every test case gets an explicit TIMEOUT (default BT_TEST_TIMEOUT_S, 120 s: at least
# 3x the idle time of any test that uses it, docs/performance.md); sanitizer builds run about
# 5-10x slower, so their timeouts are BT_SANITIZE_TIMEOUT_FACTOR (10) times longer.
set(BT_TEST_TIMEOUT_S 120 CACHE STRING "Default ctest TIMEOUT of a test case [s]")
set(BT_SANITIZE_TIMEOUT_FACTOR 10 CACHE STRING "Timeout multiplier in sanitizer builds")
function(bt_test name)
  # SLOW_SANITIZE: in a sanitized build the test is labelled slow_sanitize instead of LABEL, and
  # scripts/test-sanitize.sh leaves it out (docs/reliability.md §5).
  cmake_parse_arguments(A "SLOW_SANITIZE" "TIMEOUT;LABEL" "SOURCES;DEPS" ${ARGN})
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT ${BT_TEST_TIMEOUT_S})
  endif()
  if(BT_SANITIZE)
    math(EXPR A_TIMEOUT "${A_TIMEOUT} * ${BT_SANITIZE_TIMEOUT_FACTOR}")
    if(A_SLOW_SANITIZE)
      set(A_LABEL slow_sanitize)
    endif()
  endif()
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_DEPS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
      BT_SOURCE_DIR="${CMAKE_SOURCE_DIR}" BT_BINARY_DIR="${CMAKE_BINARY_DIR}")
  # An empty LABELS value would shift every later key onto a value: list it only when set.
  set(props TIMEOUT ${A_TIMEOUT} ENVIRONMENT "BT_BIN_DIR=${CMAKE_BINARY_DIR}/bin")
  if(A_LABEL)
    list(APPEND props LABELS ${A_LABEL})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${props})
endfunction()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Modules in data-flow order; each src/<module> has its own CMakeLists.txt.
set(BT_MODULES common ingest signal twin identify fit calibrate prognosis update fleet)
foreach(module ${BT_MODULES})
  if(EXISTS ${CMAKE_SOURCE_DIR}/src/${module}/CMakeLists.txt)
    add_subdirectory(src/${module})
  endif()
endforeach()
# Static-link order (users first) for the pkg-config file.
set(BT_MODULES_LINK_ORDER fleet update prognosis calibrate fit identify twin signal ingest common)

file(GLOB _app_dirs LIST_DIRECTORIES true ${CMAKE_SOURCE_DIR}/apps/*)
foreach(dir ${_app_dirs})
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

add_subdirectory(python)
include(${CMAKE_SOURCE_DIR}/cmake/install.cmake)

if(BT_BUILD_TESTS)
  include(CTest)
  include(GoogleTest)
  find_package(GTest REQUIRED)
  file(GLOB _test_dirs LIST_DIRECTORIES true ${CMAKE_SOURCE_DIR}/tests/*)
  foreach(dir ${_test_dirs})
    if(EXISTS ${dir}/CMakeLists.txt)
      add_subdirectory(${dir})
    endif()
  endforeach()
endif()

if(BT_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB _bench_dirs LIST_DIRECTORIES true ${CMAKE_SOURCE_DIR}/bench/*)
  foreach(dir ${_bench_dirs})
    if(EXISTS ${dir}/CMakeLists.txt)
      add_subdirectory(${dir})
    endif()
  endforeach()
endif()

if(BT_FUZZ AND EXISTS ${CMAKE_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()
