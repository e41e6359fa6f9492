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
function(bt_library name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  add_library(bt_${name} STATIC ${A_SOURCES})
  target_include_directories(bt_${name} PUBLIC ${CMAKE_SOURCE_DIR}/src)
  target_link_libraries(bt_${name} PUBLIC ${A_DEPS})
endfunction()

# bt_test(NAME SOURCES ... DEPS ... [LABEL l]): one GoogleTest executable registered with ctest.
# One label only: gtest_discover_tests passes PROPERTIES through a command line that splits a
# label list into key-value pairs, so a second label would silently become a bogus property.
function(bt_test name)
  cmake_parse_arguments(A "" "TIMEOUT;LABEL" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_DEPS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
      BT_SOURCE_DIR="${CMAKE_SOURCE_DIR}" BT_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
      PROPERTIES LABELS "${A_LABEL}" ENVIRONMENT "BT_BIN_DIR=${CMAKE_BINARY_DIR}/bin")
endfunction()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Modules in data-flow order; each src/<module> has its own CMakeLists.txt.
foreach(module common ingest signal twin fit calibrate update)
  if(EXISTS ${CMAKE_SOURCE_DIR}/src/${module}/CMakeLists.txt)
    add_subdirectory(src/${module})
  endif()
endforeach()

file(GLOB _app_dirs LIST_DIRECTORIES true ${CMAKE_SOURCE_DIR}/apps/*)
foreach(dir ${_app_dirs})
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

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
