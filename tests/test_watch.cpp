// tests/test_watch.cpp — `tileshade watch` end to end: the real executable on a temporary copy of
// master_shader/, real inotify, real compiles and probe children. An edit lands as a new
// generation with the picture of the edited source; a broken file, a deleted file and a key that
// hangs, an include cycle and an unreadable file are reported while the last good picture stays;
// SIGINT leaves nothing behind.
#include "tests/watch_helpers.h"

#include <sys/prctl.h>

#include <cstdio>

namespace tileshade::test {

namespace {
/// Command lines of this process's children still running after up to `ms` milliseconds
/// (children that ended meanwhile are reaped).
std::vector<std::string> liveChildren(int ms) {
  std::vector<std::string> live;
  for (int waited = 0; waited <= ms; waited += 20) {
    while (waitpid(-1, nullptr, WNOHANG) > 0) {
    }
    live.clear();
    for (const auto& p : fs::directory_iterator("/proc")) {
      const std::string stat = readText(p.path().string() + "/stat");
      const size_t close = stat.rfind(')');
      if (close == std::string::npos || close + 4 >= stat.size()) continue;
      int ppid = 0;
      char state = 0;
      if (sscanf(stat.c_str() + close + 2, "%c %d", &state, &ppid) != 2) continue;
      if (ppid == getpid() && state != 'Z') live.push_back(readText(p.path().string() + "/cmdline"));
    }
    if (live.empty()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return live;
}
}  // namespace

TEST_CASE("watch: an edit saved by rename lands as a new generation with the edited source's exact picture") {
  const std::string root = shaderCopy("watch-edit");
  WatchProcess w;
  startWatch(&w, root, {"--reloads", "1"});
  const nlohmann::json before = waitForStats(w, 120, [](const nlohmann::json& j) { return j["watch"]["generation"] >= 1; });
  const FloatImage original = readImage(root + "/frame.exr");
  replaceIn(root + "/master_shader/shading_constants.h", "#define TS_TRANSLUCENT_AMBIENT 0.05",
            "#define TS_TRANSLUCENT_AMBIENT 0.25");
  REQUIRE(w.wait(300) == 0);
  INFO(w.log());
  const nlohmann::json after = readStats(root);
  CHECK(after["watch"]["generation"] > before["watch"]["generation"]);
  CHECK(after["catalog_generation"] == after["watch"]["generation"]);
  CHECK(after["watch"]["last_error"] == "");
  CHECK(after["watch"]["keys_rebuilt"] >= 1);
  CHECK(after["kernel_calls_permutation"] > 0);
  CHECK(after["watch"]["last_reload"]["first_frame_s"] > 0);
  const FloatImage edited = readImage(root + "/frame.exr"), expected = expectedPicture(root);
  CHECK(edited.rgba == expected.rgba);  // bit-exact: fp16 -> float is exact
  CHECK(edited.rgba != original.rgba);  // and the edit shows
  CHECK(w.log().find("reload 1 done") != std::string::npos);
}

TEST_CASE("watch: an undeclared PERM_ macro is shown with file:line and the previous picture stays") {
  const std::string root = shaderCopy("watch-scan-error");
  WatchProcess w;
  startWatch(&w, root, {"--reloads", "1"});
  // The start-up keys done first (two builders may still publish them after a failed reload).
  const nlohmann::json before = waitForStats(w, 120, [](const nlohmann::json& j) {
    return j["watch"]["generation"] >= 1 && j["watch"]["keys_pending"] == 0 && j["catalog_generation"] == j["watch"]["generation"];
  });
  const FloatImage original = readImage(root + "/frame.exr");
  const std::string file = root + "/master_shader/surface.inc";
  const std::string text = readText(file);
  const size_t lines_before = size_t(std::count(text.begin(), text.end(), '\n'));
  saveByRename(file, text + "#if PERM_MAT_GLASS\n#endif\n");
  REQUIRE(w.wait(120) == 0);
  INFO(w.log());
  const nlohmann::json after = readStats(root);
  const std::string err = after["watch"]["last_error"];
  CHECK(err.find("master_shader/surface.inc:" + std::to_string(lines_before + 1) + ":") != std::string::npos);
  CHECK(err.find("PERM_MAT_GLASS") != std::string::npos);
  CHECK(after["watch"]["generation"] == before["watch"]["generation"]);
  CHECK(after["watch"]["last_reload"]["scan_s"] > 0);  // the scan that found it, timed
  CHECK(w.log().find("reload 1 failed: ") != std::string::npos);
  CHECK(readImage(root + "/frame.exr").rgba == original.rgba);
}

TEST_CASE("watch: a deleted include is reported, rendering goes on, and restoring it reloads") {
  const std::string root = shaderCopy("watch-delete");
  WatchProcess w;
  startWatch(&w, root, {"--reloads", "2"});
  waitForStats(w, 120, [](const nlohmann::json& j) { return j["watch"]["generation"] >= 1; });
  const std::string file = root + "/master_shader/shading_constants.h";
  const std::string text = readText(file);
  fs::remove(file);
  const nlohmann::json broken = waitForStats(w, 60, [](const nlohmann::json& j) { return j["watch"]["reloads"] >= 1; });
  const std::string err = broken["watch"]["last_error"];
  INFO(err);
  CHECK(err.find("shading_constants.h") != std::string::npos);
  CHECK(err.find("not found") != std::string::npos);
  saveByRename(file, text);  // re-created: the folder watch sees it
  REQUIRE(w.wait(300) == 0);
  INFO(w.log());
  const nlohmann::json after = readStats(root);
  CHECK(after["watch"]["last_error"] == "");
  CHECK(after["watch"]["reloads"] == 2);
}

TEST_CASE("watch: an include cycle is reported with file:line, rendering goes on, and breaking it reloads") {
  const std::string root = shaderCopy("watch-cycle");
  WatchProcess w;
  startWatch(&w, root, {"--reloads", "2"});
  const nlohmann::json before = waitForStats(w, 120, [](const nlohmann::json& j) {
    return j["watch"]["generation"] >= 1 && j["watch"]["keys_pending"] == 0 && j["catalog_generation"] == j["watch"]["generation"];
  });
  const FloatImage original = readImage(root + "/frame.exr");
  const std::string file = root + "/master_shader/store_quad.inc";
  const std::string text = readText(file);
  saveByRename(file, "#include \"master_shader/store_quad.inc\"\n" + text);  // includes itself, unguarded
  const nlohmann::json broken = waitForStats(w, 120, [](const nlohmann::json& j) { return j["watch"]["reloads"] >= 1; });
  const std::string err = broken["watch"]["last_error"];
  INFO(err);
  CHECK(err.find("master_shader/store_quad.inc:1:") != std::string::npos);
  CHECK(broken["watch"]["generation"] == before["watch"]["generation"]);
  CHECK(readImage(root + "/frame.exr").rgba == original.rgba);
  saveByRename(file, text);
  REQUIRE(w.wait(300) == 0);
  INFO(w.log());
  const nlohmann::json after = readStats(root);
  CHECK(after["watch"]["last_error"] == "");
  CHECK(after["watch"]["reloads"] == 2);
}

TEST_CASE("watch: a shader file that cannot be read is reported, rendering goes on, and a readable one reloads") {
  const std::string root = shaderCopy("watch-unreadable");
  WatchProcess w;
  startWatch(&w, root, {});
  const nlohmann::json before = waitForStats(w, 120, [](const nlohmann::json& j) {
    return j["watch"]["generation"] >= 1 && j["watch"]["keys_pending"] == 0 && j["catalog_generation"] == j["watch"]["generation"];
  });
  const FloatImage original = readImage(root + "/frame.exr");
  const std::string file = root + "/master_shader/shading_constants.h";
  const std::string text = readText(file);
  // The tests may run as root, for whom file modes do not stop a read: a symbolic link to itself,
  // moved into place in one rename, exists but every open fails (ELOOP).
  fs::create_symlink("shading_constants.h", file + ".loop");
  fs::rename(file + ".loop", file);
  const nlohmann::json broken = waitForStats(w, 120, [](const nlohmann::json& j) { return j["watch"]["reloads"] >= 1; });
  const std::string err = broken["watch"]["last_error"];
  INFO(err);
  CHECK(err.find("shading_constants.h") != std::string::npos);
  CHECK(err.find("cannot open") != std::string::npos);
  CHECK(broken["watch"]["generation"] == before["watch"]["generation"]);
  CHECK(readImage(root + "/frame.exr").rgba == original.rgba);
  fs::remove(file);
  saveByRename(file, text);
  const nlohmann::json after = waitForStats(w, 300, [](const nlohmann::json& j) { return j["watch"]["last_error"] == ""; });
  CHECK(after["watch"]["generation"] > before["watch"]["generation"]);
  kill(w.pid, SIGINT);
  CHECK(w.wait(60) == 0);
  INFO(w.log());
  CHECK(readImage(root + "/frame.exr").rgba == original.rgba);  // the restored source's picture
}

TEST_CASE("watch: a key whose kernel loops forever is refused by the probe while its subtiles stay on the übershader") {
  const std::string root = shaderCopy("watch-hang");
  // Every key without the skin material hangs (most of the scene's keys: skin is rare); the
  // übershader (all features) does not.
  replaceIn(root + "/master_shader/master_shader.c", "  const uint32_t stride = job->row_stride;\n",
            "  const uint32_t stride = job->row_stride;\n#if !PERM_MAT_SKIN\n  for (;;) __asm__ volatile(\"\");\n#endif\n");
  WatchProcess w;
  startWatch(&w, root, {"--probe-seconds", "1", "--rebuild-keys", "6"});
  const nlohmann::json j = waitForStats(w, 240, [](const nlohmann::json& s) { return s["watch"]["keys_refused"] >= 1; });
  const std::string err = j["watch"]["last_error"];
  CHECK(err.find("timed-out") != std::string::npos);
  CHECK(err.find("MatSkin") == std::string::npos);  // the refused key has no skin
  kill(w.pid, SIGINT);
  CHECK(w.wait(60) == 0);
}

TEST_CASE("watch: with the whole key set to rebuild, the pending count falls to 0 (the other specular mode's keys are not counted)") {
  // The embedded set holds keys of both specular modes; a watch runs one. With sg, its own keys are
  // a few, the other mode's many: counted as pending, the count never fell to 0.
  const std::string root = shaderCopy("watch-pending");
  WatchProcess w;
  startWatch(&w, root, {"--spec", "sg"}, 0);
  const nlohmann::json j = waitForStats(w, 120, [](const nlohmann::json& j) {
    return j["watch"]["generation"] >= 1 && j["watch"]["keys_pending"] == 0 && j["catalog_generation"] == j["watch"]["generation"];
  });
  CHECK(j["watch"]["keys_rebuilt"] >= 1);
  CHECK(j["watch"]["last_error"] == "");
  kill(w.pid, SIGINT);
  CHECK(w.wait(60) == 0);
}

TEST_CASE("watch: SIGINT during a build exits cleanly, leaving no scratch folder and no child process") {
  const std::string root = shaderCopy("watch-sigint");
  // Orphans of watch (its compile servers, probes) become this process's children, so that none
  // can outlive it unseen.
  REQUIRE(prctl(PR_SET_CHILD_SUBREAPER, 1) == 0);
  WatchProcess w;
  startWatch(&w, root, {"--rebuild-keys", "20"});
  waitForStats(w, 120, [](const nlohmann::json& j) { return j["watch"]["generation"] >= 1; });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // a key compile is running now
  const std::string log = w.log();
  const size_t at = log.find("scratch ");
  REQUIRE(at != std::string::npos);
  const std::string scratch = log.substr(at + 8, log.find(')', at) - at - 8);
  REQUIRE(fs::exists(scratch));
  kill(w.pid, SIGINT);
  REQUIRE(w.wait(60) == 0);
  CHECK_FALSE(fs::exists(scratch));
  CHECK(w.log().find("interrupted") != std::string::npos);
  // No process still runs on the copy (a compile, a probe).
  for (const auto& p : fs::directory_iterator("/proc")) {
    const std::string cmd = readText(p.path().string() + "/cmdline");
    CHECK(cmd.find(root + "/master_shader") == std::string::npos);
  }
  // And no child of watch outlived it (a compile server ends with its builder thread).
  CHECK(liveChildren(200).empty());
}

}  // namespace tileshade::test
