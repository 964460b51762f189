# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)
project(vibroimpact VERSION 0.1.0 LANGUAGES CXX)

option(VIBROIMPACT_BUILD_TESTS "Build the tests" ON)
option(VIBROIMPACT_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(VIBROIMPACT_BUILD_EXAMPLES "Build the C++ examples of the library API (examples/cpp/)" ON)
option(VIBROIMPACT_BUILD_PYTHON "Build the Python module (python/) when pybind11 and Python are found" ON)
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
# MPI (OpenMPI from Debian) is optional: with it, `sweep` run under mpirun spreads its units
# of work over the ranks (src/distributed/); without it the same commands run on one machine.
set(MPI_CXX_SKIP_MPICXX TRUE)  # the C API only, no deprecated C++ bindings
find_package(MPI COMPONENTS CXX QUIET)
option(VIBROIMPACT_MPI "Build the MPI work distribution (default: on when MPI is found)" ${MPI_CXX_FOUND})
if(VIBROIMPACT_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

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
list(FILTER VIBROIMPACT_LIB_SOURCES EXCLUDE REGEX "/src/(cli|distributed/mpi_plugin)/")
add_library(vibroimpact_lib STATIC ${VIBROIMPACT_LIB_SOURCES})
add_library(vibroimpact::vibroimpact ALIAS vibroimpact_lib)
set_target_properties(vibroimpact_lib PROPERTIES OUTPUT_NAME vibroimpact)
target_compile_features(vibroimpact_lib PUBLIC cxx_std_20)
target_include_directories(vibroimpact_lib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${VIBROIMPACT_GENERATED_INCLUDE_DIR}>
  $<INSTALL_INTERFACE:include>)
# fmt and toml++ are also compiled into the library (src/util/fmt_implementation.cpp,
# src/formats/toml_implementation.cpp), so the command-line tool needs no shared library of
# theirs (it is a static program: see vibroimpact below).
target_link_libraries(vibroimpact_lib
  PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE Ceres::ceres tomlplusplus::tomlplusplus fmt::fmt nlohmann_json::nlohmann_json)
vibroimpact_enable_warnings(vibroimpact_lib)
if(VIBROIMPACT_MPI)
  # MPI is linked only into the module vibroimpact-mpi.so, which the library opens in a process
  # started by an MPI launcher (src/distributed/mpi_backend.hpp): no other process loads MPI.
  include(GNUInstallDirs)
  add_library(vibroimpact_mpi MODULE src/distributed/mpi_plugin/mpi_plugin.cpp)
  set_target_properties(vibroimpact_mpi PROPERTIES PREFIX "" OUTPUT_NAME vibroimpact-mpi
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR} CXX_VISIBILITY_PRESET hidden)
  target_link_libraries(vibroimpact_mpi PRIVATE MPI::MPI_CXX)
  vibroimpact_enable_warnings(vibroimpact_mpi)
  install(TARGETS vibroimpact_mpi LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/vibroimpact)
  target_link_libraries(vibroimpact_lib PRIVATE ${CMAKE_DL_LIBS})
  target_compile_definitions(vibroimpact_lib PRIVATE VIBROIMPACT_HAVE_MPI=1
    VIBROIMPACT_MPI_MODULE_INSTALLED="${CMAKE_INSTALL_FULL_LIBDIR}/vibroimpact/vibroimpact-mpi.so"
    VIBROIMPACT_MPI_MODULE_RELATIVE="${CMAKE_INSTALL_LIBDIR}/vibroimpact/vibroimpact-mpi.so"
    VIBROIMPACT_MPI_MODULE_BUILT="$<TARGET_FILE:vibroimpact_mpi>")
  add_dependencies(vibroimpact_lib vibroimpact_mpi)
endif()

# The command-line tool: a thin layer over the library, built twice.
# - `vibroimpact-full`: every command, dynamically linked (Ceres for `identify`, the MPI module
#   opened on demand).
# - `vibroimpact`: the same commands as a static program (static-pie: no shared library to
#   load or relocate at start-up, about 1 ms less at every start, address randomisation kept).
#   It hands `identify` and the ranks started by an MPI launcher to `vibroimpact-full`
#   (src/cli/launcher/hand_over.cpp). It links the library's archive and the C and C++
#   runtimes only, not the library's usage requirements (Ceres and its shared libraries,
#   which nothing it runs references). The linker's warning that dlopen in a static program
#   needs this glibc at run time is about the MPI module's loader (src/distributed/job.cpp),
#   which this program never reaches: it hands MPI runs over first.
file(GLOB_RECURSE VIBROIMPACT_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
list(FILTER VIBROIMPACT_CLI_SOURCES EXCLUDE REGEX "/src/cli/(launcher/|identify_command\\.cpp|full_front_end\\.cpp)")
add_library(vibroimpact_cli_objects OBJECT ${VIBROIMPACT_CLI_SOURCES})
target_link_libraries(vibroimpact_cli_objects PUBLIC vibroimpact_lib CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
vibroimpact_enable_warnings(vibroimpact_cli_objects)
add_executable(vibroimpact-full src/cli/identify_command.cpp src/cli/full_front_end.cpp)
target_link_libraries(vibroimpact-full PRIVATE vibroimpact_cli_objects)
vibroimpact_enable_warnings(vibroimpact-full)
add_library(vibroimpact_front_objects OBJECT src/cli/launcher/hand_over.cpp)
target_link_libraries(vibroimpact_front_objects PRIVATE vibroimpact_cli_objects)
vibroimpact_enable_warnings(vibroimpact_front_objects)
# Not under a sanitizer: its runtime is a shared library.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  set(VIBROIMPACT_STATIC_FRONT_DEFAULT OFF)
else()
  set(VIBROIMPACT_STATIC_FRONT_DEFAULT ON)
endif()
option(VIBROIMPACT_STATIC_FRONT "Link the vibroimpact executable as a static program (static-pie)"
  ${VIBROIMPACT_STATIC_FRONT_DEFAULT})
add_executable(vibroimpact $<TARGET_OBJECTS:vibroimpact_cli_objects> $<TARGET_OBJECTS:vibroimpact_front_objects>)
if(VIBROIMPACT_STATIC_FRONT)
  if(VIBROIMPACT_UNITY_GROUPS)
    # A unity object joins identification files that use Ceres with files the front needs.
    message(FATAL_ERROR "VIBROIMPACT_STATIC_FRONT needs VIBROIMPACT_UNITY_GROUPS=OFF")
  endif()
  target_link_libraries(vibroimpact PRIVATE $<TARGET_FILE:vibroimpact_lib> Threads::Threads)
  target_link_options(vibroimpact PRIVATE -static-pie)
else()
  # Dynamically linked (sanitizers): the library with its usage requirements, --as-needed.
  target_link_libraries(vibroimpact PRIVATE vibroimpact_lib ${CMAKE_DL_LIBS})
  target_link_options(vibroimpact PRIVATE LINKER:--as-needed -static-libstdc++ -static-libgcc)
endif()
add_dependencies(vibroimpact vibroimpact_lib vibroimpact-full)
vibroimpact_enable_warnings(vibroimpact)

# The sanitizer and fuzz presets compile in unity groups (cmake/unity_groups.cmake).
include(cmake/unity_groups.cmake)
vibroimpact_unity_groups(vibroimpact_lib)
vibroimpact_unity_groups(vibroimpact_cli_objects)

# Install and export, so other CMake projects can find_package(vibroimpact) and link
# vibroimpact::vibroimpact.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set_target_properties(vibroimpact_lib PROPERTIES EXPORT_NAME vibroimpact)
install(TARGETS vibroimpact_lib EXPORT vibroimpactTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS vibroimpact vibroimpact-full RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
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
if(VIBROIMPACT_BUILD_PYTHON)
  add_subdirectory(python)
endif()
