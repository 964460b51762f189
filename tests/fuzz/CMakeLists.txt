# SPDX-License-Identifier: MIT
# libFuzzer targets (clang only): configure with the `fuzz` preset, then run e.g.
#   build/fuzz/tests/fuzz/fuzz_case_file tests/fuzz/corpus/case_file -max_total_time=60
# scripts/fuzz.sh runs each for a given time; scripts/test.sh does so briefly in CI.
#
# The targets link their own copy of the readers' layers, not vibroimpact_lib: the readers
# (formats, design spec, measurement CSV, sweep store) need only the layers at or below design
# (docs/architecture.md) and a few files above it (the sweep store and its record file, the
# measurement CSV), 68 of the library's 115 sources, so
# `cmake --build --preset fuzz` compiles only those (scripts/fuzz.sh, CI's fuzz phase).
set(VIBROIMPACT_FUZZ_TARGETS case_file units measurement_csv mass_table_csv design_spec sweep_record)
set(root ${PROJECT_SOURCE_DIR}/src)
file(GLOB VIBROIMPACT_FUZZ_SOURCES CONFIGURE_DEPENDS
  ${root}/formats/*.cpp ${root}/model/*.cpp ${root}/distributed/*.cpp ${root}/simulation/*.cpp
  ${root}/analysis/*.cpp ${root}/design/*.cpp)
# toml++ is compiled in (src/formats/toml_implementation.cpp, with its 3.3 defect mended there),
# so the fuzzers see toml++'s parser instrumented as well.
# Continuation (one- and two-parameter, branch switching) and basin maps: no reader reaches
# them (no fuzz target links one of their objects), and they are among the slowest files to
# compile instrumented. A reader that comes to need one fails to link here, naming it.
list(FILTER VIBROIMPACT_FUZZ_SOURCES EXCLUDE REGEX
  "/analysis/(continuation|two_parameter_continuation|branch_switching|orbit_equations|basins|basin_[a-z_]+)\\.cpp$")
list(APPEND VIBROIMPACT_FUZZ_SOURCES ${root}/output/sweep_store.cpp ${root}/output/record_file.cpp
  ${root}/identification/measurement_csv.cpp ${root}/identification/measured_data.cpp)
add_library(vibroimpact_fuzz_readers STATIC ${VIBROIMPACT_FUZZ_SOURCES})
target_include_directories(vibroimpact_fuzz_readers PUBLIC ${PROJECT_SOURCE_DIR}/include
  ${VIBROIMPACT_GENERATED_INCLUDE_DIR})
target_compile_features(vibroimpact_fuzz_readers PUBLIC cxx_std_20)
target_link_libraries(vibroimpact_fuzz_readers PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE tomlplusplus::tomlplusplus fmt::fmt nlohmann_json::nlohmann_json)
set(index 0)
foreach(name ${VIBROIMPACT_FUZZ_TARGETS})
  math(EXPR index "${index} + 1")
  add_executable(fuzz_${name} fuzz_targets.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE VIBROIMPACT_FUZZ_TARGET=${index})
  target_link_libraries(fuzz_${name} PRIVATE vibroimpact_fuzz_readers)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(fuzz_targets)
foreach(name ${VIBROIMPACT_FUZZ_TARGETS})
  add_dependencies(fuzz_targets fuzz_${name})
endforeach()
