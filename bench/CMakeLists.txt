# SPDX-License-Identifier: MIT
find_package(benchmark REQUIRED)
file(GLOB VIBROIMPACT_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
add_executable(vibroimpact_bench ${VIBROIMPACT_BENCH_SOURCES})
target_link_libraries(vibroimpact_bench PRIVATE vibroimpact_lib benchmark::benchmark benchmark::benchmark_main)
vibroimpact_enable_warnings(vibroimpact_bench)
target_compile_definitions(vibroimpact_bench PRIVATE VIBROIMPACT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_custom_target(bench COMMAND vibroimpact_bench --benchmark_counters_tabular=true
  DEPENDS vibroimpact_bench USES_TERMINAL)
