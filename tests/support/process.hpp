#pragma once
// Runs roadloop (or a shell script) as a child process, for every test that runs the command:
// arguments without a shell (or shell text through /bin/sh for the simple cases), stdout and
// stderr to files, a wall-clock limit (the child is SIGKILLed when it runs over), and the
// child's own resource usage (peak RSS) from wait4. Needs ROADLOOP_EXE (and ROADLOOP_SOURCE_DIR
// for roadloopShell).

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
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

}  // namespace roadloop::test
