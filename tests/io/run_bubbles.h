#pragma once
// Runs the built `bubbles` binary (BUBBLES_EXE, defined by the test target) the way a user
// does, for the tests that check exit codes, messages and files.
#include <sys/wait.h>
#include <cstdlib>
#include <fstream>
#include <string>
#include "test_dir.h"

namespace bubbles::testing {

/// What a run of the binary gave: exit code (-1: killed by a signal) and its output.
struct Result {
  int exit_code = -1;
  std::string out, err;
};

/// Runs `bubbles ARGS` with `dir` as working folder; stdout and stderr go to files there
/// (so stdout is not a terminal: plain progress lines). `env` ("VAR=value ...") is set
/// for this run alone.
inline Result run_bubbles(const TestDir& dir, const std::string& args, const std::string& env = "") {
  const std::string out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = "cd '" + dir.path().string() + "' && " + (env.empty() ? "" : "env " + env + " ") +
                          "'" BUBBLES_EXE "' " + args + " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  Result r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_all(out);
  r.err = read_all(err);
  return r;
}

inline bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

inline void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

}  // namespace bubbles::testing
