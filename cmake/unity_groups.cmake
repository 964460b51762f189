# SPDX-License-Identifier: MIT
# Unity groups of the sanitizer tree (the preset sanitize sets VIBROIMPACT_UNITY_GROUPS; the
# fuzz tree could use them too, not tried yet): the files of one group compile as one unit,
# so the templates they share (Eigen's dense decompositions and products, fmt, nlohmann/json,
# the integrators) are instantiated and compiled once per group instead of once per file.
# docs/ci-time.md has the measured CPU times.
#
# A group holds files of one directory that define no two helpers of the same name in their
# anonymous namespaces (they would collide in one translation unit). A file in no group, a new
# file included, compiles alone: so adding a file never breaks this build, and a file that
# comes to collide with another of its group is moved out of it (or its helper renamed).
# Left alone on purpose: fmt_implementation.cpp and toml_implementation.cpp (they compile a
# library's implementation, whose headers must not come before them); result_writers.cpp and
# shortest_number.cpp (the CSV writer, changing in another branch). The release tree does not
# use this: the shipped build compiles file by file.
option(VIBROIMPACT_UNITY_GROUPS
  "Compile the library and the CLI in the unity groups below (preset sanitize)" OFF)
function(vibroimpact_unity_groups target)
  if(NOT VIBROIMPACT_UNITY_GROUPS)
    return()
  endif()
  set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
  set(root ${PROJECT_SOURCE_DIR}/src)
  set_source_files_properties(
    ${root}/analysis/amplitude_spectrum.cpp ${root}/analysis/attractor_search_bytes.cpp
    ${root}/analysis/attractors.cpp ${root}/analysis/basin_classify.cpp
    ${root}/analysis/basin_option_fields.cpp ${root}/analysis/basin_run.cpp
    ${root}/analysis/basins.cpp ${root}/analysis/bifurcation_branch.cpp
    TARGET_DIRECTORY ${target} PROPERTIES UNITY_GROUP analysis_0)
  # No group for branch_switching, brute_force_diagram, chaos_test, continuation,
  # fixed_point_extrapolation, harmonic_orbit, known_orbit_capture, known_tracks: as one group
  # they took 146.5 s of CPU, file by file 129.1 s (their templates are their own).
  set_source_files_properties(
    ${root}/analysis/lyapunov.cpp ${root}/analysis/monodromy.cpp ${root}/analysis/orbit_equations.cpp
    ${root}/analysis/period_detection.cpp ${root}/analysis/periodic_orbit.cpp
    ${root}/analysis/plausibility.cpp ${root}/analysis/regime.cpp
    ${root}/analysis/regime_classification.cpp
    TARGET_DIRECTORY ${target} PROPERTIES UNITY_GROUP analysis_2)
  set_source_files_properties(
    ${root}/analysis/regime_setup.cpp ${root}/analysis/run_measures.cpp
    ${root}/analysis/sigma_reference.cpp ${root}/analysis/steady_window.cpp
    ${root}/analysis/steady_window_collector.cpp ${root}/analysis/study_option_fields.cpp
    ${root}/analysis/study_plausibility.cpp ${root}/analysis/sweep.cpp
    TARGET_DIRECTORY ${target} PROPERTIES UNITY_GROUP analysis_3)
  set_source_files_properties(
    ${root}/analysis/sweep_grid.cpp ${root}/analysis/sweep_point.cpp
    ${root}/analysis/sweep_scheduler.cpp ${root}/analysis/sweep_seeds.cpp
    ${root}/analysis/sweep_sigma.cpp ${root}/analysis/sweep_units.cpp
    ${root}/analysis/transient_settling.cpp ${root}/analysis/two_parameter_continuation.cpp
    TARGET_DIRECTORY ${target} PROPERTIES UNITY_GROUP analysis_4)
  set_source_files_properties(
    ${root}/cli/basins_command.cpp ${root}/cli/case_input.cpp ${root}/cli/continue_branches.cpp
    ${root}/cli/design_command.cpp ${root}/cli/field_flags.cpp ${root}/cli/figure_flags.cpp
    ${root}/cli/main.cpp ${root}/cli/plot_command.cpp
    TARGET_DIRECTORY ${target} PROPERTIES UNITY_GROUP cli_0)
  set_source_files_properties(
    ${root}/cli/continue_command.cpp ${root}/cli/continue_durable.cpp ${root}/cli/progress_line.cpp
    ${root}/cli/regime_command.cpp ${root}/cli/study_interrupt.cpp ${root}/cli/study_options.cpp
    ${root}/cli/study_warnings.cpp ${root}/cli/sweep_ranks.cpp
    TARGET_DIRECTORY ${target} PROPERTIES UNITY_GROUP cli_1)
  set_source_files_properties(
    ${root}/cli/simulate_command.cpp ${root}/cli/threads_flag.cpp
    TARGET_DIRECTORY ${target} PROPERTIES UNITY_GROUP cli_2)
  set_source_files_properties(
    ${root}/design/design_check.cpp ${root}/design/design_limits.cpp
    ${root}/design/design_option_fields.cpp ${root}/design/design_plausibility.cpp
    ${root}/design/design_recommendation.cpp ${root}/design/design_spec.cpp
    ${root}/design/envelope_check.cpp ${root}/design/envelope_point_bytes.cpp
    TARGET_DIRECTORY ${target} PROPERTIES UNITY_GROUP design_0)
  set_source_files_properties(
    ${root}/design/fatigue_damage.cpp ${root}/design/load_histogram.cpp
    ${root}/design/operating_envelope.cpp ${root}/design/rainflow.cpp
    ${root}/design/shake_out_loads.cpp ${root}/design/startup_transient.cpp
    ${root}/design/verdict.cpp
    TARGET_DIRECTORY ${target} PROPERTIES UNITY_GROUP design_1)
  set_source_files_properties(
    ${root}/distributed/job.cpp ${root}/distributed/rank_threads.cpp
    ${root}/distributed/work_pool.cpp
    TARGET_DIRECTORY ${target} PROPERTIES UNITY_GROUP distributed_0)
  set_source_files_properties(
    ${root}/formats/atomic_file.cpp ${root}/formats/case_enum_names.cpp ${root}/formats/case_file.cpp
    ${root}/formats/case_keys.cpp ${root}/formats/key_suggestion.cpp
    ${root}/formats/mass_table_csv.cpp ${root}/formats/option_fields.cpp
    ${root}/formats/text_file.cpp
    TARGET_DIRECTORY ${target} PROPERTIES UNITY_GROUP formats_0)
  set_source_files_properties(
    ${root}/formats/sweep_axis.cpp ${root}/formats/toml_document.cpp
    TARGET_DIRECTORY ${target} PROPERTIES UNITY_GROUP formats_1)
  set_source_files_properties(
    ${root}/identification/fit_covariance.cpp ${root}/identification/fit_inputs.cpp
    ${root}/identification/fit_model.cpp ${root}/identification/fit_optimum.cpp
    ${root}/identification/fit_solve.cpp ${root}/identification/fit_starts.cpp
    ${root}/identification/fit_status.cpp ${root}/identification/identification_option_fields.cpp
    TARGET_DIRECTORY ${target} PROPERTIES UNITY_GROUP identification_0)
  set_source_files_properties(
    ${root}/identification/identify.cpp ${root}/identification/measured_data.cpp
    ${root}/identification/measurement_csv.cpp ${root}/identification/model_sampling.cpp
    ${root}/identification/signal_estimates.cpp
    TARGET_DIRECTORY ${target} PROPERTIES UNITY_GROUP identification_1)
  set_source_files_properties(
    ${root}/model/case_validation.cpp ${root}/model/mass_laws.cpp ${root}/model/run_settings.cpp
    ${root}/model/static_equilibrium.cpp
    TARGET_DIRECTORY ${target} PROPERTIES UNITY_GROUP model_0)
  set_source_files_properties(
    ${root}/output/basin_output.cpp ${root}/output/basin_store.cpp ${root}/output/design_report.cpp
    ${root}/output/distributed_basins.cpp ${root}/output/distributed_sweep.cpp
    ${root}/output/html_report.cpp ${root}/output/identification_report.cpp
    ${root}/output/record_file.cpp
    TARGET_DIRECTORY ${target} PROPERTIES UNITY_GROUP output_0)
  set_source_files_properties(
    ${root}/output/continuation_store.cpp ${root}/output/regime_start.cpp
    ${root}/output/run_folder.cpp ${root}/output/study_output.cpp
    ${root}/output/timeseries_csv_writer.cpp
    TARGET_DIRECTORY ${target} PROPERTIES UNITY_GROUP output_1)
  set_source_files_properties(
    ${root}/plot/basin_figures.cpp ${root}/plot/curve_thinning.cpp ${root}/plot/decimation.cpp
    ${root}/plot/figure.cpp ${root}/plot/figure_series.cpp ${root}/plot/gnuplot.cpp
    ${root}/plot/render.cpp ${root}/plot/run_measure_figures.cpp
    TARGET_DIRECTORY ${target} PROPERTIES UNITY_GROUP plot_0)
  set_source_files_properties(
    ${root}/plot/simulation_figures.cpp ${root}/plot/units.cpp
    TARGET_DIRECTORY ${target} PROPERTIES UNITY_GROUP plot_1)
  set_source_files_properties(
    ${root}/simulation/exact_flight.cpp ${root}/simulation/run_cost.cpp
    ${root}/simulation/simulate.cpp
    TARGET_DIRECTORY ${target} PROPERTIES UNITY_GROUP simulation_0)
endfunction()
