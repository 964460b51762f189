# SPDX-License-Identifier: MIT
# libFuzzer targets (clang only): configure with the `fuzz` preset, then run e.g.
#   build/fuzz/tests/fuzz/fuzz_case_file tests/fuzz/corpus/case_file -max_total_time=60
# scripts/fuzz.sh runs each for a given time; scripts/test.sh does so briefly in CI.
set(VIBROIMPACT_FUZZ_TARGETS case_file units measurement_csv mass_table_csv design_spec sweep_record)
set(index 0)
foreach(name ${VIBROIMPACT_FUZZ_TARGETS})
  math(EXPR index "${index} + 1")
  add_executable(fuzz_${name} fuzz_targets.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE VIBROIMPACT_FUZZ_TARGET=${index})
  target_link_libraries(fuzz_${name} PRIVATE vibroimpact_lib)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
