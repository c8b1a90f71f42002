// skinrender run as a child process, the way a user, a shell script or the systemd unit runs
// it: its exit code, its stdout and stderr together, its wall time and its own peak RSS. For
// tests whose target defines SKINRENDER_EXE (the built binary's path).
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <vector>

namespace skin::test {

struct ChildRun {
  int exit_code = -1;  // -1: killed (by us, after the time limit) or not started
  std::string output;  // stdout and stderr together
  double wall_s = 0.0;
  double peak_rss_mib = 0.0;  // ru_maxrss of the child
};

// Runs skinrender with `args`, killing it after `limit_s` so a blocked reader or a hang fails
// the test instead of holding it.
inline ChildRun runSkinrender(const std::vector<std::string>& args, double limit_s = 10.0) {
  ChildRun run;
  int out[2];
  if (::pipe2(out, O_CLOEXEC) != 0) return run;
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(out[1], 1);
    ::dup2(out[1], 2);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(SKINRENDER_EXE));
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(SKINRENDER_EXE, argv.data());
    ::_exit(127);
  }
  ::close(out[1]);
  bool killed = false;
  for (;;) {
    const double left_s =
        limit_s - std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (left_s <= 0.0) {
      ::kill(pid, SIGKILL);
      killed = true;
      break;
    }
    pollfd p{out[0], POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left_s * 1000.0) + 1) <= 0) continue;
    char buffer[4096];
    const ssize_t n = ::read(out[0], buffer, sizeof buffer);
    if (n <= 0) break;
    run.output.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(out[0]);
  int status = 0;
  rusage usage{};
  ::wait4(pid, &status, 0, &usage);
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.peak_rss_mib = static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB
  if (!killed && WIFEXITED(status)) run.exit_code = WEXITSTATUS(status);
  return run;
}

}  // namespace skin::test
