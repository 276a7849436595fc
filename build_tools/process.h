// build_tools/process.h — running a child process with captured output, and finding tools.
#pragma once
#include <functional>
#include <string>
#include <vector>

namespace tileshade::build {

struct ProcessResult {
  int exit_code = -1;       ///< exit status, 128 + signal, or -1 when it could not be started
  std::string out;          ///< captured stdout
  std::string err;          ///< captured stderr (or why it could not be started)
  bool started() const { return exit_code != -1; }
};

/// Runs argv[0] (searched on PATH when it has no '/') with the given arguments, optionally in
/// directory cwd, and waits for it. stdin is /dev/null.
ProcessResult runProcess(const std::vector<std::string>& argv, const std::string& cwd = "");

/// As runProcess, with a wall-clock limit: past `seconds` the child is killed (SIGKILL) and
/// *timed_out set. The child gets no core file and a CPU-time limit one second above the wall
/// limit, so neither a crash nor a spin leaves anything behind.
ProcessResult runProcessLimited(const std::vector<std::string>& argv, double seconds, bool* timed_out);

/// Runs a command with stdout and stderr merged into one pipe, calling on_line for every line
/// as it arrives (without the newline). Returns the exit code as runProcess does; *err says why
/// it could not be started.
int runProcessLines(const std::vector<std::string>& argv, const std::string& cwd,
                    const std::function<void(const std::string& line)>& on_line, std::string* err);

/// The full path of an executable named `name` on PATH, else in the fallback directories;
/// empty when none is found.
std::string findExecutable(const std::string& name, const std::vector<std::string>& fallback_dirs = {});

/// The path of the running executable (/proc/self/exe).
std::string selfExecutable();

/// tileshade-build, the small executable that answers probe-blob and compile-server: the one
/// beside this executable (an installed bin/), else the build tree's (<dir>/../build_tools/),
/// each only when owned by this user or root and writable by no one else; else this executable. It starts in about 10 ms, tileshade (which links libclang for
/// the scan) in about 0.1 s: the difference is paid per probe.
std::string buildToolExecutable();
/// The same, for an executable at `self`.
std::string buildToolExecutableBeside(const std::string& self);

/// "a b 'c d'": argv as a shell-quoted command line (for messages and ninja files).
std::string shellJoin(const std::vector<std::string>& argv);
std::string shellQuote(const std::string& arg);
/// Splits a launcher such as "ccache" or "env X=1 distcc" at spaces (no quoting).
std::vector<std::string> splitWords(const std::string& text);

}  // namespace tileshade::build
