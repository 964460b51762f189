// SPDX-License-Identifier: MIT
#pragma once
// The built `vibroimpact` binary (VIBROIMPACT_CLI) as a child process that a test can stop
// part-way (SIGKILL, SIGINT) once its durable store holds a number of records: the scaffolding
// of the resume tests (sweep_resume_test, continuation_resume_test). No shell: the arguments
// go to execv as they are.
#include <signal.h>
#include <unistd.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/test_helpers.hpp"

namespace vibroimpact::testing {

struct CliExit {
  int exit_code = -1;   // -1 when ended by a signal
  bool killed = false;  // ended by a signal
  std::string err;      // what it wrote to stderr
};

/// Starts `vibroimpact ARGS` with stderr to `err_file` and stdout to /dev/null; its pid.
inline pid_t spawn_cli(const std::vector<std::string>& args, const std::filesystem::path& err_file) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::FILE* err = std::freopen(err_file.c_str(), "w", stderr);
    std::FILE* out = std::freopen("/dev/null", "w", stdout);
    (void)err, (void)out;
    std::string cli = VIBROIMPACT_CLI;
    std::vector<std::string> copy = args;
    std::vector<char*> argv{cli.data()};
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(cli.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

inline CliExit wait_cli(pid_t pid, const std::filesystem::path& err_file) {
  int status = 0;
  waitpid(pid, &status, 0);
  CliExit r;
  r.killed = WIFSIGNALED(status);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = read_text_file(err_file);
  return r;
}

inline CliExit run_cli(const std::vector<std::string>& args, const std::filesystem::path& err_file) {
  return wait_cli(spawn_cli(args, err_file), err_file);
}

/// `a` followed by `b`.
inline std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

/// The record lines of a store (every line after the '#' header), as written, with '\n'.
inline std::vector<std::string> store_record_lines(const std::filesystem::path& store) {
  std::vector<std::string> lines;
  if (!std::filesystem::exists(store)) return lines;
  std::istringstream in(read_text_file(store));
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') lines.push_back(line + "\n");
  return lines;
}

inline std::size_t count_store_records(const std::filesystem::path& store) { return store_record_lines(store).size(); }

/// Sends `signal` to the running command `pid` once `store` holds `records` records, and
/// waits for it. When it finishes first, returns its exit (killed false). Bounded: after
/// 120 s without that many records it is killed and reported as not stopped (killed false).
inline CliExit signal_after(pid_t pid, const std::filesystem::path& store, std::size_t records, int signal,
                            const std::filesystem::path& err_file) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (count_store_records(store) < records) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {  // finished before it could be stopped
      CliExit r;
      r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      r.err = read_text_file(err_file);
      return r;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      CliExit r = wait_cli(pid, err_file);
      r.killed = false;
      r.err = "still running without " + std::to_string(records) + " records in " + store.string() + " after 120 s\n" +
              r.err;
      return r;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  kill(pid, signal);
  return wait_cli(pid, err_file);
}

}  // namespace vibroimpact::testing
