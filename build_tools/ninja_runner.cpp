// build_tools/ninja_runner.cpp — ninja's output parsed through a NINJA_STATUS marker.
#include "build_tools/ninja_runner.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "build_tools/process.h"
#include "build_tools/progress_line.h"

namespace tileshade::build {

namespace {

constexpr const char* kMarker = "@@ts ";

}  // namespace

NinjaRun runNinja(const std::string& ninja, const std::string& out_dir, int jobs, bool terminal, std::ostream& log) {
  NinjaRun run;
  const auto t0 = std::chrono::steady_clock::now();
  setenv("NINJA_STATUS", "@@ts %f %t@@ ", 1);
  bool in_failure = false, skip_command_line = false, status_shown = false;
  std::string last_desc;
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  auto clearStatus = [&] {
    if (terminal && status_shown) log << "\r\033[K";
    status_shown = false;
  };
  auto showStatus = [&] {
    const double e = elapsed();
    const std::string line = progressLine(run.finished, run.total, run.failed.size(), e);
    if (terminal) {
      log << "\r\033[K" << line << "  " << last_desc.substr(0, 60) << std::flush;
      status_shown = true;
    } else {
      log << line << "  " << last_desc << "\n";
    }
  };
  auto onLine = [&](const std::string& line) {
    if (line.rfind(kMarker, 0) == 0) {
      in_failure = false;
      const size_t close = line.find("@@ ", 5);
      unsigned long f = 0, t = 0;
      if (close != std::string::npos && std::sscanf(line.c_str() + 5, "%lu %lu", &f, &t) == 2) {
        run.finished = f;
        run.total = t;
        last_desc = line.substr(close + 3);
      }
      showStatus();
      return;
    }
    if (line.rfind("FAILED: ", 0) == 0) {
      clearStatus();
      std::string first = line.substr(8);
      if (const size_t sp = first.find(' '); sp != std::string::npos) first.resize(sp);
      run.failed.push_back(first);
      in_failure = true;
      skip_command_line = true;
      log << "FAILED: " << last_desc << "\n";
      return;
    }
    if (in_failure && skip_command_line) {  // the command ninja echoes after FAILED:
      skip_command_line = false;
      return;
    }
    if (line.rfind("ninja: ", 0) == 0) {
      if (line.find("Entering directory") != std::string::npos || line.find("no work to do") != std::string::npos ||
          line.find("build stopped") != std::string::npos)
        return;
      if (line.find("error") != std::string::npos) run.error = line;
    }
    clearStatus();
    log << line << "\n";
    if (!in_failure && terminal && run.total) showStatus();
  };
  std::string err;
  run.exit_code = runProcessLines({ninja, "-C", out_dir, "-k", "0", "-j", std::to_string(jobs)}, "", onLine, &err);
  unsetenv("NINJA_STATUS");
  if (run.exit_code < 0) run.error = err;
  if (terminal && status_shown) log << "\n";
  run.seconds = elapsed();
  return run;
}

}  // namespace tileshade::build
