// SPDX-License-Identifier: MIT
// The `vibroimpact` executable is a static program (static-pie: no shared library to load, so
// about 1 ms less at every start). Two kinds of run cannot be done by a static program, and it
// hands them, with the whole command line unchanged, to the full front end `vibroimpact-full`
// installed beside it (the same commands, dynamically linked):
// - `identify`: the only user of Ceres, which comes with about twenty shared libraries
//   (cholmod, lapack, blas, gfortran, glog, ...) that every other command would otherwise load;
// - a rank started by an MPI launcher: MPI is a shared library (opened on demand, see
//   src/distributed/mpi_backend.hpp), and a static program cannot load one.
// execv keeps the process (its id, environment and open files), so mpirun's bookkeeping, the
// messages, exit codes and signals are those of the real command.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "../commands.hpp"
#include "vibroimpact/distributed/work_pool.hpp"
#include "vibroimpact/errors.hpp"

namespace vibroimpact::cli {
namespace {

constexpr const char* kFullFrontEnd = "vibroimpact-full";

// The full front end beside the running executable (build tree and installed bin/ alike).
std::filesystem::path full_front_end_path() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw InputError("cannot locate the running executable: " + ec.message());
  return self.parent_path() / kFullFrontEnd;
}

// `what`: the runs handed over, for the message if the full front end cannot be run.
[[noreturn]] void exec_full_front_end(const std::string& what, std::vector<std::string> words) {
  const std::string program = full_front_end_path().string();
  words.insert(words.begin(), program);
  std::vector<char*> argv;
  argv.reserve(words.size() + 1);
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  ::execv(program.c_str(), argv.data());
  throw InputError("cannot run " + program + " (" + std::strerror(errno) + "): vibroimpact hands " + what +
                   " to it, and it is installed beside vibroimpact");
}

}  // namespace

void hand_over_runs_done_elsewhere(int argc, char** argv) {
  if (!distributed::started_by_mpi_launcher()) return;
  exec_full_front_end("the runs under an MPI launcher", std::vector<std::string>(argv + 1, argv + argc));
}

void add_identify_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "identify", "Fit case parameters (e.g. the Taylor impact-law coefficients) to measured motion");
  // Everything after `identify`, --help included, goes to the full front end untouched.
  cmd->set_help_flag();
  cmd->prefix_command();
  cmd->allow_extras();
  cmd->callback([cmd] {
    std::vector<std::string> words{"identify"};
    const std::vector<std::string> rest = cmd->remaining();
    words.insert(words.end(), rest.begin(), rest.end());
    exec_full_front_end("identify", std::move(words));
  });
}

}  // namespace vibroimpact::cli
