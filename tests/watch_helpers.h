// tests/watch_helpers.h — running the real `tileshade watch` in tests: the process, its stats,
// editor-style saves, and the expected picture of a source built by another path.
#pragma once
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <thread>

#include <nlohmann/json.hpp>

#include "scene/hdr_image.h"
#include "tests/build_test_helpers.h"

namespace tileshade::test {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// A running `tileshade watch` (stdout and stderr to root/log).
struct WatchProcess {
  pid_t pid = -1;
  std::string root;
  ~WatchProcess() {  // a failed test stops it as a user would (it removes its scratch folder)
    if (pid > 0) {
      kill(pid, SIGINT);
      if (wait(30) < 0) {
        kill(pid, SIGKILL);
        waitpid(pid, nullptr, 0);
      }
    }
  }
  /// Waits for the exit; returns its status (-1 on timeout).
  int wait(double seconds) {
    const auto end = Clock::now() + std::chrono::duration<double>(seconds);
    while (Clock::now() < end) {
      int status = 0;
      if (waitpid(pid, &status, WNOHANG) == pid) {
        pid = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return -1;
  }
  std::string log() const { return readText(root + "/log"); }
};

/// `rebuild_keys` 0: every used key, then the embedded set's others (watch's default).
inline void startWatch(WatchProcess* w, const std::string& root, const std::vector<std::string>& extra,
                       int rebuild_keys = 2) {
  std::vector<std::string> argv = {TILESHADE_EXE, "watch", "--scene", "default", "--width", "96", "--height", "64",
                                   "--source", root + "/master_shader", "--cache", root + "/cache",
                                   "--interval", "50", "--out", root + "/frame.exr", "--stats", root + "/stats.json",
                                   "--quiet", "--workers", "2"};
  if (rebuild_keys > 0) argv.insert(argv.end(), {"--rebuild-keys", std::to_string(rebuild_keys)});
  argv.insert(argv.end(), extra.begin(), extra.end());
  w->root = root;
  const std::string log = root + "/log";
  w->pid = fork();
  REQUIRE(w->pid >= 0);
  if (w->pid == 0) {
    FILE* f = freopen(log.c_str(), "w", stderr);
    (void)f;
    dup2(2, 1);
    std::vector<char*> a;
    for (std::string& s : argv) a.push_back(s.data());
    a.push_back(nullptr);
    execv(a[0], a.data());
    _exit(127);
  }
}

inline nlohmann::json readStats(const std::string& root) {
  const std::string text = readText(root + "/stats.json");
  return text.empty() ? nlohmann::json() : nlohmann::json::parse(text, nullptr, false);
}

/// Waits until the stats JSON satisfies `ok` (it is rewritten atomically per generation).
inline nlohmann::json waitForStats(const WatchProcess& w, double seconds, const std::function<bool(const nlohmann::json&)>& ok) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end) {
    const nlohmann::json j = readStats(w.root);
    if (j.is_object() && j.contains("watch") && ok(j)) return j;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  INFO(w.log());
  FAIL("watch did not reach the expected state in time");
  return {};
}

/// Saves like an editor that writes a temporary and renames it over the file.
inline void saveByRename(const std::string& path, const std::string& text) {
  writeText(path + ".swp~", text);
  fs::rename(path + ".swp~", path);
}

inline void replaceIn(const std::string& path, const std::string& from, const std::string& to) {
  std::string text = readText(path);
  const size_t at = text.find(from);
  REQUIRE(at != std::string::npos);
  saveByRename(path, text.replace(at, from.size(), to));
}

inline FloatImage readImage(const std::string& path) {
  FloatImage img;
  std::string err;
  INFO(err);
  REQUIRE(readFloatExr(path, &img, &err));
  return img;
}

inline bool cpuHasAvx512() { return cpuSupports(KernelIsa::Avx512); }

/// What the edited source renders: its übershader blob built by tileshade-build and rendered by
/// `tileshade render --mode perm` from that one-blob catalog (another path than watch's).
inline FloatImage expectedPicture(const std::string& root) {
  writeText(root + "/uber.keys", "k7fff\n");
  const build::ProcessResult b = runBuildTool({"build", "--keys", root + "/uber.keys", "--isa",
                                               cpuHasAvx512() ? "avx512" : "avx2", "--source",
                                               root + "/master_shader/master_shader.c", "--include", root, "--out",
                                               root + "/expected", "-j", "1"});
  INFO(b.out << b.err);
  REQUIRE(b.exit_code == 0);
  const build::ProcessResult r = build::runProcess({TILESHADE_EXE, "render", "--scene", "default", "--width", "96",
                                                    "--height", "64", "--mode", "perm", "--permutations",
                                                    root + "/expected", "--out", root + "/expected.exr"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  return readImage(root + "/expected.exr");
}


}  // namespace tileshade::test
