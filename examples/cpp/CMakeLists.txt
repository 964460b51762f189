# SPDX-License-Identifier: MIT
# C++ examples of the library API, built by the main build and run as tests so they cannot rot.
add_executable(paper_regime paper_regime.cpp)
target_link_libraries(paper_regime PRIVATE vibroimpact::vibroimpact)
target_compile_definitions(paper_regime PRIVATE VIBROIMPACT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
vibroimpact_enable_warnings(paper_regime)
if(VIBROIMPACT_BUILD_TESTS)
  add_test(NAME example.cpp.paper_regime COMMAND paper_regime ${PROJECT_SOURCE_DIR}/examples/paper_dual_spring.toml)
  set_tests_properties(example.cpp.paper_regime PROPERTIES TIMEOUT 300 LABELS example)
endif()
