# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)
project(vibroimpact VERSION 0.1.0 LANGUAGES CXX)

option(VIBROIMPACT_BUILD_TESTS "Build the tests" ON)
option(VIBROIMPACT_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(VIBROIMPACT_BUILD_EXAMPLES "Build the C++ examples of the library API (examples/cpp/)" ON)
option(VIBROIMPACT_BUILD_FUZZERS "Build the libFuzzer targets of the input readers (clang; preset fuzz)" OFF)
option(VIBROIMPACT_WERROR "Treat compiler warnings as errors in every target of ours (CI sets it)" OFF)

# compile_commands.json in the build directory, for scripts/tidy.sh and editors.
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Dependencies: all from Debian packages, installed by scripts/install-deps.sh.
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)

# The warnings of every target of ours (library, CLI, tests, benchmarks, examples), and
# -Werror on top with VIBROIMPACT_WERROR. Dependencies' headers are system includes (imported
# targets), so their warnings do not count.
set(VIBROIMPACT_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(VIBROIMPACT_WERROR)
  # GCC 12 at -O3 reports std::string internals inlined into our code as maybe-uninitialized
  # or overlapping (false positives, GCC bugs 105329 and 105651): warnings, not errors.
  list(APPEND VIBROIMPACT_WARNINGS -Werror -Wno-error=maybe-uninitialized -Wno-error=restrict)
endif()
function(vibroimpact_enable_warnings target)
  target_compile_options(${target} PRIVATE ${VIBROIMPACT_WARNINGS})
endfunction()

# vibroimpact/version.hpp from project(): used by `vibroimpact --version`, installed with the
# headers.
set(VIBROIMPACT_GENERATED_INCLUDE_DIR ${CMAKE_CURRENT_BINARY_DIR}/include)
configure_file(cmake/version.hpp.in ${VIBROIMPACT_GENERATED_INCLUDE_DIR}/vibroimpact/version.hpp @ONLY)

# The library: every source under src/ except the command-line front end.
file(GLOB_RECURSE VIBROIMPACT_LIB_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(FILTER VIBROIMPACT_LIB_SOURCES EXCLUDE REGEX "/src/cli/")
add_library(vibroimpact_lib STATIC ${VIBROIMPACT_LIB_SOURCES})
add_library(vibroimpact::vibroimpact ALIAS vibroimpact_lib)
set_target_properties(vibroimpact_lib PROPERTIES OUTPUT_NAME vibroimpact)
target_compile_features(vibroimpact_lib PUBLIC cxx_std_20)
target_include_directories(vibroimpact_lib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${VIBROIMPACT_GENERATED_INCLUDE_DIR}>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(vibroimpact_lib
  PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE Ceres::ceres tomlplusplus::tomlplusplus fmt::fmt nlohmann_json::nlohmann_json)
vibroimpact_enable_warnings(vibroimpact_lib)

# The command-line tool: a thin layer over the library.
file(GLOB_RECURSE VIBROIMPACT_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
add_executable(vibroimpact ${VIBROIMPACT_CLI_SOURCES})
target_link_libraries(vibroimpact PRIVATE vibroimpact_lib CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
vibroimpact_enable_warnings(vibroimpact)

# Install and export, so other CMake projects can find_package(vibroimpact) and link
# vibroimpact::vibroimpact.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set_target_properties(vibroimpact_lib PROPERTIES EXPORT_NAME vibroimpact)
install(TARGETS vibroimpact_lib EXPORT vibroimpactTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS vibroimpact RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ ${VIBROIMPACT_GENERATED_INCLUDE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT vibroimpactTargets NAMESPACE vibroimpact::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vibroimpact)
configure_package_config_file(cmake/vibroimpactConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/vibroimpactConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vibroimpact)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/vibroimpactConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/vibroimpactConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/vibroimpactConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vibroimpact)

if(VIBROIMPACT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VIBROIMPACT_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
if(VIBROIMPACT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(VIBROIMPACT_BUILD_EXAMPLES)
  add_subdirectory(examples/cpp)
endif()
