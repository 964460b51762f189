# SPDX-License-Identifier: MIT
# One test executable per *_test.cpp file; shared helpers in tests/support/.
find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB VIBROIMPACT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(test_source ${VIBROIMPACT_TEST_SOURCES})
  get_filename_component(test_name ${test_source} NAME_WE)
  add_executable(${test_name} ${test_source})
  target_link_libraries(${test_name} PRIVATE vibroimpact_lib GTest::gtest GTest::gtest_main
    nlohmann_json::nlohmann_json fmt::fmt)
  target_include_directories(${test_name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  vibroimpact_enable_warnings(${test_name})
  target_compile_definitions(${test_name} PRIVATE
    VIBROIMPACT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    VIBROIMPACT_CLI="$<TARGET_FILE:vibroimpact>")
  add_dependencies(${test_name} vibroimpact)
  gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

# The examples run in CI as they are shipped (figures and report included): they cannot rot.
file(GLOB VIBROIMPACT_EXAMPLES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/paper_*_mass.toml
     ${PROJECT_SOURCE_DIR}/examples/paper_dual_spring.toml)
foreach(example ${VIBROIMPACT_EXAMPLES})
  get_filename_component(example_name ${example} NAME_WE)
  add_test(NAME example.${example_name}
           COMMAND vibroimpact simulate ${example} -o ${CMAKE_BINARY_DIR}/example_out/${example_name} --quiet)
  set_tests_properties(example.${example_name} PROPERTIES TIMEOUT 300 LABELS example)
endforeach()
add_test(NAME example.identify_paper_taylor_contact
         COMMAND vibroimpact identify ${PROJECT_SOURCE_DIR}/examples/paper_taylor_contact.toml
                 --measured ${PROJECT_SOURCE_DIR}/examples/measured_paper_motion.csv
                 --fit contact.alpha_10,contact.alpha_01 -o ${CMAKE_BINARY_DIR}/example_out/identify --quiet)
add_test(NAME example.regime_paper_dual_spring
         COMMAND vibroimpact regime ${PROJECT_SOURCE_DIR}/examples/paper_dual_spring.toml
                 -o ${CMAKE_BINARY_DIR}/example_out/regime_dual_spring --quiet)
# Label "example": the shipped runs (figures and reports included) that the sanitizer run of
# CI leaves out for time; the release run has them.
set_tests_properties(example.identify_paper_taylor_contact example.regime_paper_dual_spring PROPERTIES LABELS example)

# The layer order of docs/architecture.md, checked on every #include of the library.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME architecture.layer_order
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layers.py ${PROJECT_SOURCE_DIR})

# The reports in a real browser (Debian's headless chromium, DevTools protocol over a pipe):
# every image loads, nothing is fetched from the network, no console error; screenshots in
# build/release/browser_reports/. About 2 min; label "browser" (left out of the sanitizer run).
add_test(NAME browser.reports
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/check_reports.py $<TARGET_FILE:vibroimpact>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/browser_reports)
set_tests_properties(browser.reports PROPERTIES LABELS browser TIMEOUT 900 SKIP_RETURN_CODE 77)
# Every CSV loads with numpy.genfromtxt(names=True, delimiter=',') and pandas.read_csv (Debian's
# python3-numpy and python3-pandas), units in the headers.
add_test(NAME csv.plain_readers
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/csv/check_csv_loading.py $<TARGET_FILE:vibroimpact>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/csv_loading)
set_tests_properties(csv.plain_readers PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
# The same CSVs with the MATLAB-language readers (textscan, importdata, dlmread, csvread) in GNU
# Octave (Debian's octave): names, rows and the sum of every numeric column as numpy reads them.
add_test(NAME csv.octave_readers
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/csv/check_csv_octave.py $<TARGET_FILE:vibroimpact>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/csv_octave)
set_tests_properties(csv.octave_readers PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)

# The installed package works for an outside project: install into a fresh prefix, then build
# and run tests/consumer with find_package(vibroimpact) against it.
add_test(NAME package.consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK_DIR=${CMAKE_BINARY_DIR}/consumer_test -DGENERATOR=${CMAKE_GENERATOR}
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER} "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
                 -DBUILD_TYPE=${CMAKE_BUILD_TYPE} "-DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
set_tests_properties(package.consumer PROPERTIES TIMEOUT 300)

# `vibroimpact --version` prints the version of project().
add_test(NAME cli.version COMMAND vibroimpact --version)
set_tests_properties(cli.version PROPERTIES PASS_REGULAR_EXPRESSION "^${PROJECT_VERSION}\n$")
if(VIBROIMPACT_STATIC_FRONT)
  # The static front end: no shared library; without vibroimpact-full, identify and MPI ranks
  # are refused with a message (tests/scripts/static_front.sh).
  add_test(NAME cli.static_front_hands_over
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/scripts/static_front.sh $<TARGET_FILE:vibroimpact>
                   ${CMAKE_BINARY_DIR}/static_front)
endif()

# `sweep` under mpirun (tests/mpi/mpi_sweep_test.py): same files as the threaded run for 1, 2
# and 4 ranks, a rank killed mid-study and resumed, an uneven study's load balance; `design`
# under mpirun, same design.json.
if(VIBROIMPACT_MPI)
  set(mpi_sweep_test ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_sweep_test.py ${MPIEXEC_EXECUTABLE}
      $<TARGET_FILE:vibroimpact> ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/mpi_test)
  foreach(ranks 1 2 4)
    add_test(NAME mpi.sweep_same_files_n${ranks} COMMAND ${mpi_sweep_test} same ${ranks})
  endforeach()
  add_test(NAME mpi.sweep_kill_worker_rank_and_resume COMMAND ${mpi_sweep_test} kill 1)
  add_test(NAME mpi.sweep_kill_rank0_and_resume COMMAND ${mpi_sweep_test} kill 0)
  add_test(NAME mpi.sweep_uneven_load_balance COMMAND ${mpi_sweep_test} uneven)
  add_test(NAME mpi.design_same_result_n3 COMMAND ${mpi_sweep_test} design 3)
  set_tests_properties(mpi.sweep_same_files_n1 mpi.sweep_same_files_n2 mpi.sweep_same_files_n4
    mpi.sweep_kill_worker_rank_and_resume mpi.sweep_kill_rank0_and_resume mpi.sweep_uneven_load_balance
    mpi.design_same_result_n3
    PROPERTIES LABELS mpi TIMEOUT 300)
  # `basins` under mpirun (tests/mpi/mpi_basins_test.py): the same files as the threaded run
  # for 1, 2 and 4 ranks; a rank killed mid-map, then --resume: the same files.
  set(mpi_basins_test ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_basins_test.py ${MPIEXEC_EXECUTABLE}
      $<TARGET_FILE:vibroimpact> ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/mpi_test)
  foreach(ranks 1 2 4)
    add_test(NAME mpi.basins_same_files_n${ranks} COMMAND ${mpi_basins_test} same ${ranks})
  endforeach()
  add_test(NAME mpi.basins_kill_worker_rank_and_resume COMMAND ${mpi_basins_test} kill 1)
  add_test(NAME mpi.basins_kill_rank0_and_resume COMMAND ${mpi_basins_test} kill 0)
  set_tests_properties(mpi.basins_same_files_n1 mpi.basins_same_files_n2 mpi.basins_same_files_n4
    mpi.basins_kill_worker_rank_and_resume mpi.basins_kill_rank0_and_resume
    PROPERTIES LABELS mpi TIMEOUT 300)
endif()
# Two sweeps started at the same instant on one folder, 30 times: exactly one runs, the folder
# holds one study (tests/scripts/store_race.sh).
add_test(NAME store.concurrent_sweeps_one_runs
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/scripts/store_race.sh $<TARGET_FILE:vibroimpact>
                 ${PROJECT_SOURCE_DIR}/examples/paper_constant_mass.toml ${CMAKE_BINARY_DIR}/store_race 30)
set_tests_properties(store.concurrent_sweeps_one_runs PROPERTIES TIMEOUT 300)

# gnuplot children end with the command: a SIGKILLed simulate leaves no gnuplot behind
# (tests/scripts/gnuplot_child.sh, a fake slow gnuplot first in PATH).
add_test(NAME plot.gnuplot_child_ends_with_killed_command
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/scripts/gnuplot_child.sh $<TARGET_FILE:vibroimpact>
                 ${PROJECT_SOURCE_DIR}/examples/paper_constant_mass.toml ${CMAKE_BINARY_DIR}/gnuplot_child)
set_tests_properties(plot.gnuplot_child_ends_with_killed_command PROPERTIES TIMEOUT 120)

# Partial results on an early end: regime and design interrupted by SIGINT write what finished
# with the status (tests/scripts/partial_results.sh).
# An injected std::bad_alloc (support/fail_alloc.cpp, LD_PRELOADed) in a later start too;
# not under the sanitizers, whose runtime must be the first library loaded. Those runs use
# vibroimpact-full, the same commands dynamically linked: nothing can be preloaded into the
# static vibroimpact.
set(fail_alloc_args "")
if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  add_library(vibroimpact_fail_alloc SHARED support/fail_alloc.cpp)
  set(fail_alloc_args $<TARGET_FILE:vibroimpact_fail_alloc> $<TARGET_FILE:vibroimpact-full>)
endif()
add_test(NAME cli.partial_results_on_interrupt
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/scripts/partial_results.sh $<TARGET_FILE:vibroimpact>
                 ${PROJECT_SOURCE_DIR}/examples ${CMAKE_BINARY_DIR}/partial_results ${fail_alloc_args})
set_tests_properties(cli.partial_results_on_interrupt PROPERTIES TIMEOUT 300)
# SIGINT inside one long start of regime and design (polled: ends within 2 s), and design out
# of memory in an envelope point and in the load run (tests/scripts/early_end_in_start.sh).
add_test(NAME cli.early_end_in_start
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/scripts/early_end_in_start.sh $<TARGET_FILE:vibroimpact>
                 ${PROJECT_SOURCE_DIR}/examples ${CMAKE_BINARY_DIR}/early_end_in_start ${fail_alloc_args})
set_tests_properties(cli.early_end_in_start PROPERTIES TIMEOUT 120)
# A full disk (a 1 MB tmpfs) during simulate and sweep: clear errors, the store intact, resume
# byte-identical (tests/scripts/disk_full.sh). Skipped, saying so, where mounting is not permitted.
add_test(NAME cli.disk_full
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/scripts/disk_full.sh $<TARGET_FILE:vibroimpact>
                 ${PROJECT_SOURCE_DIR}/examples/paper_constant_mass.toml ${CMAKE_BINARY_DIR}/disk_full)
set_tests_properties(cli.disk_full PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS disk)
