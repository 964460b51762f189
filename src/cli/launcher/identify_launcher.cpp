// SPDX-License-Identifier: MIT
// `vibroimpact identify ...` in the main executable: hands the whole command line to the
// helper executable `vibroimpact-identify` installed beside it, which is the same front end
// with the real identify command (src/cli/identify_command.cpp) linked in.
//
// Why: identification is the only user of Ceres, and Ceres brings about twenty shared
// libraries (cholmod, lapack, blas, gfortran, glog, ...). Loading them costs 10-15 ms at every
// start of every command. Linked only into the helper (and the main executable linked with
// --as-needed), they are loaded only when `identify` runs. The helper receives the arguments
// unchanged, so help, messages and exit codes are those of the real command.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "../commands.hpp"
#include "vibroimpact/errors.hpp"

namespace vibroimpact::cli {
namespace {

constexpr const char* kHelperName = "vibroimpact-identify";

// The helper beside the running executable (build tree and installed bin/ alike).
std::filesystem::path helper_path() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw InputError("identify", "cannot locate the running executable: " + ec.message());
  return self.parent_path() / kHelperName;
}

[[noreturn]] void exec_helper(const std::vector<std::string>& arguments) {
  const std::string program = helper_path().string();
  std::vector<std::string> words{program, "identify"};
  words.insert(words.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  argv.reserve(words.size() + 1);
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  ::execv(program.c_str(), argv.data());
  throw InputError("cannot run " + program + " (" + std::strerror(errno) +
                                   "): it is installed beside vibroimpact and runs the identify command");
}

}  // namespace

void add_identify_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "identify", "Fit case parameters (e.g. the Taylor impact-law coefficients) to measured motion");
  // Everything after `identify`, --help included, goes to the helper untouched.
  cmd->set_help_flag();
  cmd->prefix_command();
  cmd->allow_extras();
  cmd->callback([cmd] { exec_helper(cmd->remaining()); });
}

}  // namespace vibroimpact::cli
