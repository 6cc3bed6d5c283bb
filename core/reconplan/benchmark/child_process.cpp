#include "reconplan/benchmark/child_process.h"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "reconplan/util/error.h"

namespace reconplan {
namespace {

ChildOutcome wait_for(pid_t which, std::vector<ChildProcess>& children) {
  for (;;) {
    int status = 0;
    rusage usage{};
    const pid_t pid = ::wait4(which, &status, 0, &usage);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw Error(std::string("waiting for a child process failed: ") + std::strerror(errno));
    }
    const auto it = std::find_if(children.begin(), children.end(), [&](const ChildProcess& c) { return c.pid == pid; });
    if (it == children.end()) continue;  // not one of ours
    ChildOutcome out;
    out.pid = pid;
    out.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
    out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->start).count();
    out.peak_memory_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
    children.erase(it);
    return out;
  }
}

}  // namespace

std::filesystem::path current_executable() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("cannot resolve /proc/self/exe: " + ec.message());
  return exe;
}

ChildProcess start_child(const std::filesystem::path& executable, const std::vector<std::string>& args,
                         const std::filesystem::path& log) {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(executable.c_str()));
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError("cannot create the log file '" + log.string() + "': " + std::strerror(errno));
  ChildProcess child;
  child.start = std::chrono::steady_clock::now();
  child.pid = ::fork();
  if (child.pid < 0) {
    ::close(fd);
    throw InputError(std::string("cannot start a child process (fork): ") + std::strerror(errno));
  }
  if (child.pid == 0) {
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    ::execv(executable.c_str(), argv.data());
    const std::string message = "cannot execute " + executable.string() + ": " + std::strerror(errno) + "\n";
    (void)!::write(STDERR_FILENO, message.data(), message.size());
    ::_exit(127);
  }
  ::close(fd);
  return child;
}

ChildOutcome wait_child(const ChildProcess& child) {
  std::vector<ChildProcess> one = {child};
  return wait_for(child.pid, one);
}

ChildOutcome wait_any_child(std::vector<ChildProcess>& children) {
  if (children.empty()) throw Error("wait_any_child: no children (a caller bug)");
  return wait_for(-1, children);
}

}  // namespace reconplan
