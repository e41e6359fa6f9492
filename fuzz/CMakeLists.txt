# libFuzzer targets, one per entry point that reads outside data (docs/reliability.md).
# Configure a separate build with clang, e.g.
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DBT_FUZZ=ON -DBT_SANITIZE=ON \
#       -DBT_BUILD_TESTS=OFF -DBT_BUILD_BENCH=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo
# and run them with scripts/fuzz.sh.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "BT_FUZZ needs clang (libFuzzer); configure with CC=clang CXX=clang++")
endif()
if(NOT BT_SANITIZE)
  message(WARNING "BT_FUZZ without BT_SANITIZE: the libraries are not built with ASan/UBSan, so "
                  "memory errors inside them go unseen. Pass -DBT_SANITIZE=ON.")
endif()

set(BT_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
# The libraries under test get libFuzzer's coverage instrumentation (without its main), so the
# fuzzer is guided by the parsers' branches and not only by the few lines of each harness.
# UBSan findings abort rather than print and continue.
foreach(lib bt_common bt_ingest bt_signal bt_twin bt_fit bt_calibrate)
  if(TARGET ${lib})
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link -fno-sanitize-recover=undefined)
  endif()
endforeach()

set(BT_FUZZ_HAVE_CALIBRATION OFF)
if(TARGET bt_calibrate AND EXISTS ${CMAKE_SOURCE_DIR}/src/calibrate/calibration_json.h)
  set(BT_FUZZ_HAVE_CALIBRATION ON)
endif()

# The seed corpora are generated at build time by bearingtwin's own writers (never dataset
# files): one generator for the readers (needs only bt_ingest, so those targets build early)
# and one for the JSON loaders.
set(BT_FUZZ_SEEDS_DIR ${CMAKE_BINARY_DIR}/fuzz/seeds)
# bt_fuzz_seeds(KIND DEPS ...): generator bt_fuzz_KIND_seeds and custom target fuzz_seeds_KIND.
function(bt_fuzz_seeds kind)
  cmake_parse_arguments(A "" "" "DEPS;DEFINES" ${ARGN})
  add_executable(bt_fuzz_${kind}_seeds make_${kind}_seeds.cc)
  target_link_libraries(bt_fuzz_${kind}_seeds PRIVATE ${A_DEPS})
  target_include_directories(bt_fuzz_${kind}_seeds PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_definitions(bt_fuzz_${kind}_seeds PRIVATE ${A_DEFINES})
  set(stamp ${BT_FUZZ_SEEDS_DIR}/.${kind}.stamp)
  add_custom_command(OUTPUT ${stamp}
                     COMMAND $<TARGET_FILE:bt_fuzz_${kind}_seeds> ${BT_FUZZ_SEEDS_DIR}
                     COMMAND ${CMAKE_COMMAND} -E touch ${stamp}
                     DEPENDS bt_fuzz_${kind}_seeds
                     COMMENT "Generating the ${kind} fuzz seeds in ${BT_FUZZ_SEEDS_DIR}")
  add_custom_target(fuzz_seeds_${kind} DEPENDS ${stamp})
endfunction()
bt_fuzz_seeds(ingest DEPS bt_ingest PkgConfig::MATIO)
if(BT_FUZZ_HAVE_CALIBRATION)
  bt_fuzz_seeds(json DEPS bt_twin bt_calibrate nlohmann_json::nlohmann_json
                DEFINES BT_FUZZ_HAVE_CALIBRATION=1)
else()
  bt_fuzz_seeds(json DEPS bt_twin nlohmann_json::nlohmann_json)
endif()

# bt_fuzz_target(NAME SEEDS kind DEPS ...): one libFuzzer executable; its seeds are seeds/NAME.
set(BT_FUZZ_TARGETS "")
function(bt_fuzz_target name)
  cmake_parse_arguments(A "" "SEEDS" "DEPS" ${ARGN})
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${A_DEPS})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${BT_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${BT_FUZZ_FLAGS})
  add_dependencies(${name} fuzz_seeds_${A_SEEDS})
  set(BT_FUZZ_TARGETS ${BT_FUZZ_TARGETS} ${name} PARENT_SCOPE)
endfunction()

bt_fuzz_target(fuzz_xjtu_csv SEEDS ingest DEPS bt_ingest)
bt_fuzz_target(fuzz_femto_csv SEEDS ingest DEPS bt_ingest)
bt_fuzz_target(fuzz_ims_csv SEEDS ingest DEPS bt_ingest)
bt_fuzz_target(fuzz_cwru_mat SEEDS ingest DEPS bt_ingest)
bt_fuzz_target(fuzz_paderborn_mat SEEDS ingest DEPS bt_ingest)
bt_fuzz_target(fuzz_twin_params_json SEEDS json DEPS bt_twin nlohmann_json::nlohmann_json)
if(BT_FUZZ_HAVE_CALIBRATION)
  bt_fuzz_target(fuzz_calibration_json SEEDS json DEPS bt_calibrate)
endif()

add_custom_target(fuzz_all DEPENDS ${BT_FUZZ_TARGETS})
# scripts/fuzz.sh reads this list to know which targets this build has.
file(WRITE ${CMAKE_BINARY_DIR}/fuzz/targets.txt "")
foreach(t ${BT_FUZZ_TARGETS})
  file(APPEND ${CMAKE_BINARY_DIR}/fuzz/targets.txt "${t}\n")
endforeach()
