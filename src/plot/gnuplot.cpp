// SPDX-License-Identifier: MIT
#include "vibroimpact/plot/gnuplot.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace vibroimpact::plot {
namespace {

bool is_executable_file(const std::filesystem::path& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
}

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

// Blocks SIGPIPE for this thread while we write to the child's stdin, so that a gnuplot that
// exits early makes write() fail with EPIPE instead of killing us; a SIGPIPE left pending is
// consumed before the old mask is restored.
class SigpipeBlock {
 public:
  SigpipeBlock() {
    sigemptyset(&pipe_set_);
    sigaddset(&pipe_set_, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &pipe_set_, &old_);
  }
  ~SigpipeBlock() {
    sigset_t pending;
    sigpending(&pending);
    if (sigismember(&pending, SIGPIPE) == 1) {
      const timespec zero{0, 0};
      while (sigtimedwait(&pipe_set_, nullptr, &zero) == SIGPIPE) {
      }
    }
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }
  SigpipeBlock(const SigpipeBlock&) = delete;
  SigpipeBlock& operator=(const SigpipeBlock&) = delete;

 private:
  sigset_t pipe_set_{}, old_{};
};

}  // namespace

std::optional<std::filesystem::path> find_executable(const std::string& executable) {
  if (executable.empty()) return std::nullopt;
  if (executable.find('/') != std::string::npos) {
    if (is_executable_file(executable)) return std::filesystem::path(executable);
    return std::nullopt;
  }
  const char* path_env = std::getenv("PATH");
  const std::string path = path_env ? path_env : "/usr/local/bin:/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= path.size()) {
    std::size_t end = path.find(':', start);
    if (end == std::string::npos) end = path.size();
    const std::string dir = path.substr(start, end - start);
    const std::filesystem::path candidate = std::filesystem::path(dir.empty() ? "." : dir) / executable;
    if (is_executable_file(candidate)) return candidate;
    start = end + 1;
  }
  return std::nullopt;
}

GnuplotRun run_gnuplot(const std::filesystem::path& gnuplot_path, std::string_view script,
                       const std::filesystem::path& working_dir, double timeout_s) {
  GnuplotRun run;
  int in_pipe[2] = {-1, -1}, out_pipe[2] = {-1, -1};
  if (::pipe2(in_pipe, O_CLOEXEC) != 0 || ::pipe2(out_pipe, O_CLOEXEC) != 0) {
    run.error_output = std::string("pipe: ") + std::strerror(errno);
    close_fd(in_pipe[0]);
    close_fd(in_pipe[1]);
    return run;
  }
  // Everything the child needs is prepared before fork: after it, only async-signal-safe calls.
  const std::string program = gnuplot_path.string();
  const std::string dir = working_dir.string();
  std::vector<char*> argv{const_cast<char*>(program.c_str()), nullptr};

  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    run.error_output = std::string("fork: ") + std::strerror(errno);
    for (int* fd : {&in_pipe[0], &in_pipe[1], &out_pipe[0], &out_pipe[1]}) close_fd(*fd);
    return run;
  }
  if (pid == 0) {
    // Child: ends with us, even when we are killed (SIGKILL leaves no chance to reap it):
    // the kernel sends it SIGKILL when we die; if we already have, it stops at once.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(126);
    // Stdin from our pipe, stdout and stderr into the other; then exec gnuplot itself.
    if (::dup2(in_pipe[0], STDIN_FILENO) < 0 || ::dup2(out_pipe[1], STDOUT_FILENO) < 0 ||
        ::dup2(out_pipe[1], STDERR_FILENO) < 0 || ::chdir(dir.c_str()) != 0)
      ::_exit(126);
    ::execv(program.c_str(), argv.data());
    ::_exit(127);
  }
  close_fd(in_pipe[0]);
  close_fd(out_pipe[1]);
  run.started = true;

  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  constexpr std::size_t output_cap = 64 * 1024;
  {
    SigpipeBlock no_sigpipe;
    ::fcntl(in_pipe[1], F_SETFL, ::fcntl(in_pipe[1], F_GETFL) | O_NONBLOCK);
    std::size_t written = 0;
    if (script.empty()) close_fd(in_pipe[1]);
    // Interleave writing the script and reading gnuplot's output, so neither side blocks.
    while (out_pipe[0] >= 0) {
      const auto now = std::chrono::steady_clock::now();
      if (now >= deadline) {
        run.timed_out = true;
        break;
      }
      const int wait_ms =
          static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now).count()) + 1;
      pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {in_pipe[1], POLLOUT, 0}};
      const nfds_t nfds = in_pipe[1] >= 0 ? 2 : 1;
      const int ready = ::poll(fds, nfds, wait_ms);
      if (ready < 0) {
        if (errno == EINTR) continue;
        break;
      }
      if (nfds == 2 && (fds[1].revents & (POLLOUT | POLLERR | POLLHUP))) {
        const ssize_t w = ::write(in_pipe[1], script.data() + written, script.size() - written);
        if (w > 0) written += static_cast<std::size_t>(w);
        if ((w < 0 && errno != EAGAIN && errno != EINTR) || written == script.size()) close_fd(in_pipe[1]);
      }
      if (fds[0].revents & (POLLIN | POLLHUP | POLLERR)) {
        char buffer[4096];
        const ssize_t r = ::read(out_pipe[0], buffer, sizeof buffer);
        if (r > 0) {
          if (run.error_output.size() < output_cap) run.error_output.append(buffer, static_cast<std::size_t>(r));
        } else if (r == 0 || (errno != EAGAIN && errno != EINTR)) {
          close_fd(out_pipe[0]);
        }
      }
    }
    close_fd(in_pipe[1]);
    close_fd(out_pipe[0]);
  }

  if (run.timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) {
    run.exit_code = WEXITSTATUS(status);
    if (run.exit_code == 127) run.error_output += "could not execute " + program;
    if (run.exit_code == 126) run.error_output += "could not enter the output folder " + dir;
  }
  return run;
}

}  // namespace vibroimpact::plot
