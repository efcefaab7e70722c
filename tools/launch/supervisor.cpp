#include "supervisor.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <stdexcept>

namespace hil::launch {
namespace {

/// write(2) all of `s` to `fd` (retrying on EINTR / short writes).
void write_all(int fd, const std::string& s) {
  std::size_t off = 0;
  while (off < s.size()) {
    const ssize_t n = ::write(fd, s.data() + off, s.size() - off);
    if (n < 0) {
      if (errno == EINTR) continue;
      return;  // stdout closed (EPIPE is ignored): nothing more to do
    }
    off += static_cast<std::size_t>(n);
  }
}

std::string pad(const std::string& s, std::size_t width) {
  return s.size() >= width ? s : s + std::string(width - s.size(), ' ');
}

}  // namespace

std::string ExitInfo::text() const {
  if (signaled) {
    const char* d = ::strsignal(signal);
    return "signal " + std::to_string(signal) + (d != nullptr ? std::string(" (") + d + ")" : std::string());
  }
  return "exit " + std::to_string(code);
}

Supervisor::Supervisor(std::vector<ChildSpec> specs) {
  for (auto& s : specs) {
    prefix_width_ = std::max(prefix_width_, s.name.size() + 2);
    Child c;
    c.spec = std::move(s);
    children_.push_back(std::move(c));
  }
}

Supervisor::~Supervisor() {
  // Never leave a child behind, whatever happened to the caller.
  bool any = false;
  for (auto& c : children_) {
    if (c.running()) {
      ::kill(-c.pid, SIGKILL);
      any = true;
    }
  }
  if (any) {
    for (auto& c : children_) {
      if (c.running()) ::waitpid(c.pid, nullptr, 0);
    }
  }
  for (auto& c : children_) close_pipes(c);
}

void Supervisor::print_line(const std::string& line) { write_all(STDOUT_FILENO, line + "\n"); }

void Supervisor::start(std::size_t i) {
  Child& c = children_.at(i);
  int out[2];
  int err[2];
  if (::pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error("pipe: " + std::string(std::strerror(errno)));
  if (::pipe2(err, O_CLOEXEC) != 0) {
    ::close(out[0]);
    ::close(out[1]);
    throw std::runtime_error("pipe: " + std::string(std::strerror(errno)));
  }
  // Everything the child needs, prepared before fork (only async-signal-safe calls after it).
  std::vector<std::string> argv_s;
  argv_s.push_back(c.spec.path);
  for (const auto& a : c.spec.args) argv_s.push_back(a);
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string exec_fail = "hil launch: cannot execute " + c.spec.path + ": ";
  const pid_t parent = ::getpid();

  const pid_t pid = ::fork();
  if (pid < 0) {
    for (int fd : {out[0], out[1], err[0], err[1]}) ::close(fd);
    throw std::runtime_error("fork: " + std::string(std::strerror(errno)));
  }
  if (pid == 0) {
    // Child: its own process group (a terminal's Ctrl-C reaches only the
    // launcher, which forwards it), default signal handling, and SIGTERM if
    // the launcher dies without stopping it.
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(126);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    for (int s : {SIGINT, SIGTERM, SIGPIPE, SIGCHLD, SIGHUP, SIGQUIT}) ::signal(s, SIG_DFL);
    ::dup2(out[1], STDOUT_FILENO);
    ::dup2(err[1], STDERR_FILENO);
    // Nothing else of the launcher: Fast DDS opens its /dev/shm lock files
    // (fastrtps_port*_el) without O_CLOEXEC and flock()s them; a child that
    // inherited one would hold the launcher's port "alive", so Fast DDS
    // would not remove the port's files when the launcher's participant goes.
    if (::close_range(3, ~0U, 0) != 0) {
      for (int fd = 3; fd < 4096; ++fd) ::close(fd);
    }
    ::execv(argv[0], argv.data());
    const int e = errno;
    (void)!::write(STDERR_FILENO, exec_fail.data(), exec_fail.size());
    const char* m = std::strerror(e);
    (void)!::write(STDERR_FILENO, m, std::strlen(m));
    (void)!::write(STDERR_FILENO, "\n", 1);
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also here: no race with a kill(-pid) right after fork
  ::close(out[1]);
  ::close(err[1]);
  ::fcntl(out[0], F_SETFL, O_NONBLOCK);
  ::fcntl(err[0], F_SETFL, O_NONBLOCK);
  close_pipes(c);
  c.out_fd = out[0];
  c.err_fd = err[0];
  c.out_buf.clear();
  c.err_buf.clear();
  c.pid = pid;
  c.term_sent = false;
  c.kill_sent = false;
  c.stopped_by_launcher = false;
  c.done = false;
  c.started_at = std::chrono::steady_clock::now();
  ++c.starts;
}

void Supervisor::forward(Child& c, int& fd, std::string& buf, int dest, bool eof_flush) {
  if (fd < 0) return;
  char tmp[65536];
  for (;;) {
    const ssize_t n = ::read(fd, tmp, sizeof tmp);
    if (n > 0) {
      buf.append(tmp, static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK)) {
      ::close(fd);  // end of file: the child (and its group) closed it
      fd = -1;
    }
    break;
  }
  const std::string prefix = pad("[" + c.spec.name + "]", prefix_width_) + " ";
  std::string lines;
  std::size_t start = 0;
  for (;;) {
    const auto nl = buf.find('\n', start);
    if (nl == std::string::npos) break;
    lines += prefix;
    lines.append(buf, start, nl - start + 1);
    start = nl + 1;
  }
  buf.erase(0, start);
  if ((fd < 0 || eof_flush) && !buf.empty()) {
    lines += prefix + buf + "\n";
    buf.clear();
  }
  if (!lines.empty()) write_all(dest, lines);
}

void Supervisor::drain(Child& c) {
  forward(c, c.out_fd, c.out_buf, STDOUT_FILENO, true);
  forward(c, c.err_fd, c.err_buf, STDERR_FILENO, true);
}

void Supervisor::close_pipes(Child& c) {
  if (c.out_fd >= 0) ::close(c.out_fd);
  if (c.err_fd >= 0) ::close(c.err_fd);
  c.out_fd = -1;
  c.err_fd = -1;
}

std::vector<ExitEvent> Supervisor::poll(std::chrono::milliseconds timeout) {
  std::vector<pollfd> fds;
  std::vector<std::pair<std::size_t, bool>> who;  // child, is stderr
  for (std::size_t i = 0; i < children_.size(); ++i) {
    const Child& c = children_[i];
    if (c.out_fd >= 0) {
      fds.push_back({c.out_fd, POLLIN, 0});
      who.emplace_back(i, false);
    }
    if (c.err_fd >= 0) {
      fds.push_back({c.err_fd, POLLIN, 0});
      who.emplace_back(i, true);
    }
  }
  // With no pipe open (every child gone) poll() just sleeps (and returns early on a signal).
  const int r = ::poll(fds.data(), fds.size(), static_cast<int>(timeout.count()));
  if (r > 0) {
    for (std::size_t k = 0; k < fds.size(); ++k) {
      if ((fds[k].revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
      Child& c = children_[who[k].first];
      if (who[k].second) {
        forward(c, c.err_fd, c.err_buf, STDERR_FILENO, false);
      } else {
        forward(c, c.out_fd, c.out_buf, STDOUT_FILENO, false);
      }
    }
  }
  std::vector<ExitEvent> events;
  for (std::size_t i = 0; i < children_.size(); ++i) {
    Child& c = children_[i];
    if (!c.running()) continue;
    // Look without reaping first: while the leader is a zombie its group id
    // cannot be reused, so whatever else of its group still runs can be
    // killed safely; then reap.
    siginfo_t si{};
    if (::waitid(P_PID, static_cast<id_t>(c.pid), &si, WEXITED | WNOHANG | WNOWAIT) != 0 || si.si_pid != c.pid) {
      continue;
    }
    ::kill(-c.pid, SIGKILL);
    int status = 0;
    if (::waitpid(c.pid, &status, 0) != c.pid) continue;
    ExitInfo info;
    if (WIFSIGNALED(status)) {
      info.signaled = true;
      info.signal = WTERMSIG(status);
    } else {
      info.code = WEXITSTATUS(status);
    }
    drain(c);
    close_pipes(c);
    c.stopped_by_launcher = c.term_sent || c.kill_sent;
    c.pid = -1;
    c.last_exit = info;
    events.push_back({i, info});
  }
  return events;
}

void Supervisor::terminate(std::size_t i) {
  Child& c = children_.at(i);
  if (!c.running() || c.term_sent) return;
  ::kill(-c.pid, SIGTERM);
  c.term_sent = true;
}

void Supervisor::terminate_all() {
  for (std::size_t i = 0; i < children_.size(); ++i) terminate(i);
}

void Supervisor::kill_all() {
  for (auto& c : children_) {
    if (!c.running()) continue;
    ::kill(-c.pid, SIGKILL);
    c.kill_sent = true;
  }
}

bool Supervisor::any_running() const noexcept {
  return std::any_of(children_.begin(), children_.end(), [](const Child& c) { return c.running(); });
}

bool Supervisor::any_service_running() const noexcept {
  return std::any_of(children_.begin(), children_.end(),
                     [](const Child& c) { return c.running() && rig::ends_on_its_own(c.spec.role); });
}

std::vector<pid_t> Supervisor::pids() const {
  std::vector<pid_t> out;
  for (const auto& c : children_) {
    if (c.running()) out.push_back(c.pid);
  }
  return out;
}

}  // namespace hil::launch
