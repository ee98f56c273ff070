#include "isoz/input/vdb_sandbox.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <exception>
#include <new>
#include <sstream>

#if defined(__unix__) || defined(__APPLE__)
#define ISOZ_HAVE_FORK 1
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#endif

#ifdef ISOZ_FUZZING_BUILD
#include <sanitizer/common_interface_defs.h>
#endif

#if defined(__SANITIZE_ADDRESS__)
#define ISOZ_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ISOZ_ASAN 1
#endif
#endif

namespace isoz::input {

VdbReadLimits resolvedLimits(const VdbReadLimits& limits, std::uintmax_t fileBytes) {
  VdbReadLimits r = limits;
  // Defaults far above what real files need: OpenVDB holds a level set in
  // about the size of its file (272 MB file: 0.28 GB) and reads ~200 MB/s.
  if (r.memoryBytes == 0) r.memoryBytes = (std::uint64_t(1) << 30) + 32 * std::uint64_t(fileBytes);
  if (!(r.cpuSeconds > 0)) r.cpuSeconds = 2.0 + std::floor(double(fileBytes) / 10e6);  // whole seconds, as RLIMIT_CPU
  return r;
}

bool limitsMemory() {
#if defined(ISOZ_HAVE_FORK) && !defined(ISOZ_ASAN)
  return true;
#else
  return false;
#endif
}

#ifdef ISOZ_HAVE_FORK
namespace {

// Exit codes of the child.
constexpr int kReadOk = 0, kReadThrew = 3, kReadOutOfMemory = 4;

std::uint64_t addressSpaceBytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  unsigned long long pages = 0;
  if (f) {
    if (std::fscanf(f, "%llu", &pages) != 1) pages = 0;
    std::fclose(f);
  }
  return std::uint64_t(pages) * std::uint64_t(sysconf(_SC_PAGESIZE));
}

std::string mib(std::uint64_t bytes) {
  std::ostringstream s;
  s << (bytes + (1u << 20) - 1) / (1u << 20) << " MiB";
  return s.str();
}

// The wall-clock bound of a limited read: 4x its CPU time, and 5 s more.
unsigned wallSeconds(const VdbReadLimits& limits) { return unsigned(std::ceil(4 * limits.cpuSeconds)) + 5; }

[[noreturn]] void child(int out, const VdbReadLimits& limits, const std::function<void()>& read) {
  // (read() may write its result to a pipe of its own: runLimited's second form.)
  // OpenVDB's warnings come again from the parent's own read.
  const int devnull = open("/dev/null", O_WRONLY);
  if (devnull >= 0) dup2(devnull, 1), dup2(devnull, 2);
  // A crash must end the child, not run the parent's crash handlers (a test
  // framework's would report a failure from the child; an application's
  // might write a crash report): the parent reports the signal.
  for (int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGXCPU, SIGTRAP, SIGALRM}) signal(sig, SIG_DFL);
#ifdef ISOZ_FUZZING_BUILD
  // Likewise libFuzzer's death callback, which a sanitizer's report in the
  // child would run: it would save the input as a crash the parent survives.
  __sanitizer_set_death_callback(nullptr);
#endif
  rlimit cpu{};
  cpu.rlim_cur = cpu.rlim_max = rlim_t(std::ceil(limits.cpuSeconds));
  setrlimit(RLIMIT_CPU, &cpu);
  // Wall time too: a child that blocks (it uses no CPU then) must not keep
  // the parent waiting on its pipe for ever. Generous, for a busy machine.
  alarm(wallSeconds(limits));
  const std::uint64_t used = limitsMemory() ? addressSpaceBytes() : 0;
  if (used > 0) {
    rlimit as{};
    as.rlim_cur = as.rlim_max = rlim_t(used + limits.memoryBytes);
    setrlimit(RLIMIT_AS, &as);
  }
  int code = kReadOk;
  std::string message;
  try {
    read();
  } catch (const std::bad_alloc&) { code = kReadOutOfMemory; } catch (const std::exception& e) {
    code = kReadThrew;
    message = e.what();
  } catch (...) {
    code = kReadThrew;
    message = "unknown error";
  }
  for (std::size_t done = 0; done < message.size();) {
    const ssize_t n = write(out, message.data() + done, message.size() - done);
    if (n <= 0) break;
    done += std::size_t(n);
  }
  _exit(code);  // no destructors, no atexit: the parent owns all of that
}

}  // namespace

namespace {

// Runs work(fd) in the child (fd: the result pipe's writing end, -1 without
// `receive`) and receive(fd) in the parent on its reading end.
void runChild(const std::string& path, const VdbReadLimits& limits, const std::function<void(int)>& work,
              const std::function<void(int)>* receive) {
  int fds[2], result[2] = {-1, -1};
  if (pipe(fds) != 0) throw InputError("cannot read " + path + ": pipe failed (" + std::to_string(errno) + ")");
  if (receive && pipe(result) != 0) {
    close(fds[0]), close(fds[1]);
    throw InputError("cannot read " + path + ": pipe failed (" + std::to_string(errno) + ")");
  }
#ifdef F_SETPIPE_SZ
  // The grid comes back through this pipe (a 2048^3 level set: 1 GB). A
  // 64 KiB pipe switches between the two processes every 64 KiB; as large a
  // pipe as an unprivileged process may have (1 MiB by default) is a
  // sixteenth of the switches. Advice: a smaller pipe still works.
  if (receive) fcntl(result[1], F_SETPIPE_SZ, 1 << 20);
#endif
  std::fflush(nullptr);  // the child must not write the parent's buffered output again
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]), close(fds[1]);
    if (receive) close(result[0]), close(result[1]);
    throw InputError("cannot read " + path + ": fork failed (" + std::to_string(errno) + ")");
  }
  if (pid == 0) {
    close(fds[0]);
    if (receive) close(result[0]);
    const int to = result[1];
    child(fds[1], limits, [&] { work(to); });
  }
  close(fds[1]);
  // The result first: the child blocks on a full pipe until it is read.
  std::exception_ptr received;
  if (receive) {
    close(result[1]);
    try {
      (*receive)(result[0]);
    } catch (...) { received = std::current_exception(); }
    close(result[0]);
  }
  std::string message;
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n > 0) {
      if (message.size() < 65536) message.append(buffer, std::size_t(n));
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      break;
    }
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw InputError("cannot read " + path + ": waitpid failed (" + std::to_string(errno) + ")");

  const std::string raise = " (the file is corrupt, or raise the limit: isoz encode --vdb-memory / --vdb-seconds)";
  if (WIFEXITED(status)) {
    const int code = WEXITSTATUS(status);
    if (code == kReadOk) {
      if (received) std::rethrow_exception(received);
      return;
    }
    if (code == kReadThrew) throw InputError(message);
    if (code == kReadOutOfMemory)
      throw InputError("OpenVDB needs more than " + mib(limits.memoryBytes) + " to read " + path + raise);
    throw InputError("OpenVDB's read of " + path + " ended with status " + std::to_string(code));
  }
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    if (sig == SIGPIPE && received) std::rethrow_exception(received);  // the parent stopped reading
    if (sig == SIGXCPU || sig == SIGKILL) {
      std::ostringstream s;
      s << "OpenVDB read " << path << " for more than " << std::ceil(limits.cpuSeconds) << " s of CPU time" << raise;
      throw InputError(s.str());
    }
    if (sig == SIGALRM) {
      std::ostringstream s;
      s << "OpenVDB's read of " << path << " took more than " << wallSeconds(limits)
        << " s of wall time (4x --vdb-seconds, and 5 s more)" << raise;
      throw InputError(s.str());
    }
    throw InputError("OpenVDB crashed reading " + path + " (signal " + std::to_string(sig) + "): the file is corrupt");
  }
  throw InputError("OpenVDB's read of " + path + " ended abnormally");
}

}  // namespace

void runLimited(const std::string& path, const VdbReadLimits& limits, const std::function<void()>& read) {
  runChild(
      path, limits, [&](int) { read(); }, nullptr);
}

bool runLimited(const std::string& path, const VdbReadLimits& limits, const std::function<void(int)>& work,
                const std::function<void(int)>& receive) {
  runChild(path, limits, work, &receive);
  return true;
}

#else

void runLimited(const std::string&, const VdbReadLimits&, const std::function<void()>&) {}
bool runLimited(const std::string&, const VdbReadLimits&, const std::function<void(int)>&,
                const std::function<void(int)>&) {
  return false;
}

#endif

}  // namespace isoz::input
