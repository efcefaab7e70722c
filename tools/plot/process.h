#pragma once
/// @file process.h
/// Running a helper program (gnuplot, git) without a shell: argv is passed
/// as given, so no file name or label is ever re-parsed by /bin/sh.
///
/// Tool-side code: it lives in tools/plot because common/ was not open to
/// this change; `hil report` links it (see tools/plot/CMakeLists.txt).

#include <string>
#include <vector>

namespace hil::plot {

struct ProcessResult {
  bool started = false;  ///< false: the program could not be run (see spawn_errno)
  int spawn_errno = 0;   ///< errno of the failed spawn (ENOENT: not found in PATH)
  int exit_code = -1;    ///< exit status; 128 + signal number if it was killed
  std::string output;    ///< what it wrote on stdout (and stderr if merged)
  bool ok() const { return started && exit_code == 0; }
};

/// Runs argv[0] (looked up in PATH when it has no '/'), stdin from /dev/null,
/// and waits for it. stdout is captured; stderr is captured into the same
/// text when `merge_stderr`, else discarded.
/// @throws std::runtime_error only if the pipe itself cannot be created.
ProcessResult run_process(const std::vector<std::string>& argv, bool merge_stderr);

/// Quotes an argument for display in a command line (never executed).
std::string shell_quote(const std::string& arg);

}  // namespace hil::plot
