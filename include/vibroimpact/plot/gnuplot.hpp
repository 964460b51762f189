// SPDX-License-Identifier: MIT
#pragma once
// Running gnuplot as a child process: fork/exec of the executable itself (never a shell),
// the script written to its standard input through a pipe, its output collected from a pipe.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace vibroimpact::plot {

/// Resolves `executable` like execvp would, but without running anything: a name without '/'
/// is looked up in the directories of $PATH; a path containing '/' is used as is. Returns the
/// path of an executable regular file, or nothing.
std::optional<std::filesystem::path> find_executable(const std::string& executable);

struct GnuplotRun {
  bool started = false;      // false: fork/exec failed (error_output says why)
  bool timed_out = false;    // killed after the timeout
  int exit_code = -1;        // gnuplot's exit status (0 = success); -1 if killed by a signal
  std::string error_output;  // what gnuplot printed (stdout and stderr), capped at 64 kB
  bool ok() const { return started && !timed_out && exit_code == 0; }
};

/// Runs `gnuplot_path` with no arguments in `working_dir`, writes `script` to its standard
/// input, closes it and waits for the process (at most timeout_s, then SIGKILL).
/// Never throws for gnuplot's own failures; they are in the returned value.
GnuplotRun run_gnuplot(const std::filesystem::path& gnuplot_path, std::string_view script,
                       const std::filesystem::path& working_dir, double timeout_s = 120.0);

}  // namespace vibroimpact::plot
