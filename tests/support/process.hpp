#pragma once
// Runs roadloop (or a shell script) as a child process, for every test that runs the command:
// arguments without a shell (or shell text through /bin/sh for the simple cases), stdout and
// stderr to files, a wall-clock limit (the child is SIGKILLed when it runs over), and the
// child's own resource usage (peak RSS) from wait4; and a function run in a forked child without
// root's privileges, for the tests of permission errors. The roadloop runners need ROADLOOP_EXE
// (and ROADLOOP_SOURCE_DIR for roadloopShell).

#include <gtest/gtest.h>

#include <fcntl.h>
#include <grp.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace roadloop::test {

/// What a child did.
struct Outcome {
  int code = -1;          ///< exit code; 128 + signal when killed
  bool timedOut = false;  ///< killed by the wall-clock limit
  std::string out, err;   ///< what it wrote
  long maxRssKb = 0;      ///< peak resident set size of the child, KiB
  double seconds = 0.0;   ///< wall-clock time
};

inline std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

inline void spit(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

/// A fresh directory per call under the test temp dir.
inline std::string freshDir(const std::string& stem) {
  std::string pattern = ::testing::TempDir() + "roadloop_" + stem + "_XXXXXX";
  const char* made = mkdtemp(pattern.data());
  return made ? std::string(made) : std::string();
}

/// Runs argv[0] with argv (no shell), stdin from `input`, in `dir`; SIGKILL after `limit`.
/// stdin, stdout and stderr go through files in `captureDir` (default: `dir`).
inline Outcome run(const std::vector<std::string>& argv, const std::string& dir,
                   const std::string& input = "",
                   std::chrono::seconds limit = std::chrono::seconds(120),
                   const std::string& captureDir = "") {
  const std::string at = captureDir.empty() ? dir : captureDir;
  const std::string in = at + "/.stdin", out = at + "/.stdout", err = at + "/.stderr";
  spit(in, input);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    const int i = open(in.c_str(), O_RDONLY);
    const int o = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (i < 0 || o < 0 || e < 0 || dup2(i, 0) < 0 || dup2(o, 1) < 0 || dup2(e, 2) < 0 ||
        chdir(dir.c_str()) != 0)
      _exit(126);
    execv(args[0], args.data());
    _exit(127);
  }
  Outcome r;
  int status = 0;
  rusage usage{};
  for (;;) {
    const pid_t done = wait4(pid, &status, WNOHANG, &usage);
    if (done == pid) break;
    if (std::chrono::steady_clock::now() - start > limit) {
      kill(pid, SIGKILL);
      wait4(pid, &status, 0, &usage);
      r.timedOut = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.maxRssKb = usage.ru_maxrss;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

#ifdef ROADLOOP_EXE
/// Runs the roadloop executable under test.
inline Outcome roadloop(const std::vector<std::string>& args, const std::string& dir,
                        const std::string& input = "",
                        std::chrono::seconds limit = std::chrono::seconds(120)) {
  std::vector<std::string> argv{ROADLOOP_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  return run(argv, dir, input, limit);
}

/// Runs `roadloop ARGS` with ARGS as shell text (paths without spaces, quoting as in sh), from
/// the source folder so `scenes/...` works; captures in a folder of its own.
inline Outcome roadloopShell(const std::string& args, const std::string& input = "",
                             std::chrono::seconds limit = std::chrono::seconds(300)) {
  static const std::string capture = freshDir("shell");
  return run({"/bin/sh", "-c", std::string("exec ") + ROADLOOP_EXE + " " + args},
             ROADLOOP_SOURCE_DIR, input, limit, capture);
}

#endif  // ROADLOOP_EXE

/// stderr is exactly one line starting "roadloop: ".
inline ::testing::AssertionResult oneErrorLine(const Outcome& r) {
  if (r.err.rfind("roadloop: ", 0) != 0)
    return ::testing::AssertionFailure() << "stderr does not start with \"roadloop: \": " << r.err;
  if (std::count(r.err.begin(), r.err.end(), '\n') != 1 || r.err.back() != '\n')
    return ::testing::AssertionFailure() << "stderr is not exactly one line: " << r.err;
  return ::testing::AssertionSuccess();
}

inline void expectOneErrorLine(const Outcome& r) {
  EXPECT_TRUE(oneErrorLine(r));
}

/// The user and group an unprivileged child runs as when this process is root (nobody, nogroup).
constexpr uid_t kNobody = 65534;
constexpr gid_t kNogroup = 65534;

/// What a function run by runUnprivileged returned.
struct Unprivileged {
  bool ran = false;    ///< the function ran (without root's privileges)
  std::string why;     ///< when it did not: why (fork, or dropping privileges, failed)
  std::string result;  ///< what it returned, or "exception: WHAT", or how the child died
};

/// Runs f() (returning std::string) in a forked child and hands back its result through a pipe.
/// When this process is root, the child first gives the paths in `own` to kNobody and kNogroup
/// (chown), so that they are nobody's own as a user's files are theirs, then drops to them with
/// no supplementary groups and checks that root cannot be regained: file permissions apply to
/// it as to any user. The child never returns into the test: it ends with _exit.
template <class F>
Unprivileged runUnprivileged(const std::vector<std::string>& own, F&& f) {
  Unprivileged r;
  int fds[2];
  if (::pipe(fds) != 0) {
    r.why = std::string("pipe: ") + std::strerror(errno);
    return r;
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    r.why = std::string("fork: ") + std::strerror(errno);
    ::close(fds[0]);
    ::close(fds[1]);
    return r;
  }
  if (pid == 0) {
    ::close(fds[0]);
    // '!' and why: privileges could not be dropped; '=' and the result: f ran.
    const auto send = [&](char tag, const std::string& text) {
      const std::string message = tag + text;
      std::size_t done = 0;
      while (done < message.size()) {
        const ssize_t n = ::write(fds[1], message.data() + done, message.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) ::_exit(2);
        done += static_cast<std::size_t>(n);
      }
      ::_exit(0);
    };
    const auto failed = [&](const char* what) {
      send('!', what + (": " + std::string(std::strerror(errno))));
    };
    if (::geteuid() == 0) {
      for (const std::string& path : own)
        if (::chown(path.c_str(), kNobody, kNogroup) != 0) failed(("chown " + path).c_str());
      if (::setgroups(0, nullptr) != 0) failed("setgroups(0)");
      if (::setgid(kNogroup) != 0) failed("setgid(65534)");
      if (::setuid(kNobody) != 0) failed("setuid(65534)");
      if (::setuid(0) == 0 || ::geteuid() == 0 || ::getegid() == 0)
        send('!', "still root after setuid(65534)");
    }
    try {
      send('=', f());
    } catch (const std::exception& e) {
      send('=', std::string("exception: ") + e.what());
    } catch (...) {
      send('=', "exception of an unknown type");
    }
    ::_exit(3);
  }
  ::close(fds[1]);
  std::string message;
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    message.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!message.empty() && message[0] == '!') {
    r.why = message.substr(1);
    return r;
  }
  r.ran = true;
  if (!message.empty() && WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    r.result = message.substr(1);
  } else {
    r.result = "the child ended without a result (" +
               (WIFSIGNALED(status) ? "signal " + std::to_string(WTERMSIG(status))
                                    : "exit " + std::to_string(WEXITSTATUS(status))) +
               ")";
  }
  return r;
}

/// Whether this is a CI run (CI set, and not to "", "0" or "false"): there a test that cannot
/// run must fail, so that no skip hides a failure.
inline bool inCi() {
  const char* ci = std::getenv("CI");
  return ci && *ci && std::strcmp(ci, "0") != 0 && std::strcmp(ci, "false") != 0;
}

}  // namespace roadloop::test

/// In a test body: skips with `why`, or fails in CI (roadloop::test::inCi()).
#define ROADLOOP_SKIP_OR_FAIL_IN_CI(why)                    \
  do {                                                      \
    if (::roadloop::test::inCi())                           \
      FAIL() << (why) << " (a failure, not a skip, in CI)"; \
    else                                                    \
      GTEST_SKIP() << (why);                                \
  } while (false)
