// tests/test_watch_live.cpp — `tileshade watch` beyond one edit: a comment-only edit (0 compiles,
// same picture), an edit storm, a full cache disk, and the --serve page (real server on
// loopback, real headless Chromium, its title read through the DevTools endpoint).
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/mount.h>
#include <sys/socket.h>

#include <httplib.h>

#include <cstring>
#include <regex>

#include "tests/support/temp_dir.h"
#include "tests/watch_helpers.h"

namespace tileshade::test {
namespace {

/// The URL port of "watch: serving http://127.0.0.1:PORT/" in the log (0 until it appears).
int servedPort(const WatchProcess& w, double seconds) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  const std::regex re("serving http://127\\.0\\.0\\.1:([0-9]+)/");
  while (Clock::now() < end) {
    std::smatch m;
    const std::string log = w.log();
    if (std::regex_search(log, m, re)) return std::stoi(m[1].str());
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return 0;
}

/// A TCP port bound on loopback (held while the object lives), or a free one once released.
struct LoopbackPort {
  int fd = -1, port = 0;
  LoopbackPort() {
    fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in sa{};
    sa.sin_family = AF_INET;
    sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    REQUIRE(bind(fd, reinterpret_cast<sockaddr*>(&sa), sizeof sa) == 0);
    REQUIRE(listen(fd, 1) == 0);
    socklen_t len = sizeof sa;
    getsockname(fd, reinterpret_cast<sockaddr*>(&sa), &len);
    port = ntohs(sa.sin_port);
  }
  void release() {
    if (fd >= 0) close(fd);
    fd = -1;
  }
  ~LoopbackPort() { release(); }
};

std::string httpGet(int port, const std::string& path) {
  httplib::Client c("127.0.0.1", port);
  c.set_connection_timeout(5);
  c.set_read_timeout(10);
  auto r = c.Get(path.c_str());
  return r && r->status == 200 ? r->body : std::string();
}

/// Headless Chromium showing a page, with its DevTools endpoint on a loopback port.
struct Browser {
  ::test::TempDir home{"ts-chromium"};
  pid_t pid = -1;
  int devtools = 0;
  Browser(const std::string& url, const std::string& log) {
    LoopbackPort p;
    devtools = p.port;
    p.release();
    // Everything is built before fork (the child of a threaded process only execs). The profile and
    // Chromium's singleton socket (made under TMPDIR) live in a short private directory under /tmp,
    // removed with this object; the log goes to LOG.
    std::vector<std::string> argv = {"/usr/bin/chromium", "--headless", "--no-sandbox", "--disable-gpu",
                                     "--no-first-run", "--disable-extensions", "--disable-sync",
                                     "--disable-background-networking", "--disable-component-update",
                                     "--remote-debugging-port=" + std::to_string(devtools),
                                     "--user-data-dir=" + home.path(), url};
    std::vector<std::string> env = {"TMPDIR=" + home.path()};
    for (char** e = environ; *e; ++e)
      if (std::strncmp(*e, "TMPDIR=", 7) != 0) env.push_back(*e);
    std::vector<char*> a, envp;
    for (std::string& s : argv) a.push_back(s.data());
    a.push_back(nullptr);
    for (std::string& s : env) envp.push_back(s.data());
    envp.push_back(nullptr);
    REQUIRE(home.ok());
    pid = fork();
    REQUIRE(pid >= 0);
    if (pid > 0) setpgid(pid, pid);  // in both, so the group exists before either side goes on
    if (pid == 0) {
      setpgid(0, 0);  // its own group: the destructor stops the browser and all its helpers
      const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
      if (fd >= 0) dup2(fd, 2), dup2(fd, 1);
      execve(a[0], a.data(), envp.data());
      _exit(127);
    }
  }
  ~Browser() {
    if (pid > 0) {
      kill(-pid, SIGTERM);
      for (int i = 0; i < 100 && waitpid(pid, nullptr, WNOHANG) != pid; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      kill(-pid, SIGKILL);
      waitpid(pid, nullptr, 0);  // reaped (or already), before `home` is removed
    }
  }
  /// The title of the page whose URL starts with `url` ("" until Chromium lists it).
  std::string title(const std::string& url) const {
    const std::string list = httpGet(devtools, "/json/list");
    const nlohmann::json j = nlohmann::json::parse(list, nullptr, false);
    if (!j.is_array()) return "";
    for (const auto& page : j)
      if (page.value("type", "") == "page" && page.value("url", "").rfind(url, 0) == 0) return page.value("title", "");
    return "";
  }
};

/// Waits until the page title matches `re` and `accept` takes the match; returns the title.
std::string waitForTitle(const Browser& b, const std::string& url, const std::string& re, double seconds,
                         const WatchProcess& w, const std::function<bool(const std::smatch&)>& accept = nullptr) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  const std::regex pattern(re);
  std::string last;
  while (Clock::now() < end) {
    last = b.title(url);
    std::smatch m;
    if (std::regex_search(last, m, pattern) && (!accept || accept(m))) return last;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  INFO("last title: " << last << "\nwatch log:\n" << w.log());
  FAIL("the page title never matched " << re);
  return "";
}

uint64_t titleNumber(const std::string& title, const std::string& word) {
  std::smatch m;
  const std::regex re(word + " ([0-9]+)");
  return std::regex_search(title, m, re) ? std::stoull(m[1].str()) : 0;
}

}  // namespace

TEST_CASE("watch: a comment-only edit is live at once with 0 compiles and the same picture") {
  const std::string root = shaderCopy("watch-comment");
  WatchProcess w;
  startWatch(&w, root, {"--reloads", "1"});
  // Every used key built first: the reload's compiles are then the edit's alone.
  const nlohmann::json before = waitForStats(w, 120, [](const nlohmann::json& j) {
    return j["watch"]["generation"] >= 1 && j["watch"]["keys_pending"] == 0 && j["catalog_generation"] == j["watch"]["generation"];
  });
  const FloatImage original = readImage(root + "/frame.exr");
  const std::string file = root + "/master_shader/shading_constants.h";
  saveByRename(file, readText(file) + "\n/* a comment only: nothing can change */\n");
  REQUIRE(w.wait(120) == 0);
  INFO(w.log());
  const nlohmann::json after = readStats(root);
  CHECK(after["watch"]["generation"] > before["watch"]["generation"]);
  CHECK(after["watch"]["last_reload"]["compiles"] == 0);
  CHECK(after["watch"]["last_reload"]["scan_s"] == 0);  // answered before any scan
  CHECK(after["watch"]["last_error"] == "");
  CHECK(readImage(root + "/frame.exr").rgba == original.rgba);
}

TEST_CASE("watch: an edit storm of 100 saves in a second ends on the last save's exact picture") {
  const std::string root = shaderCopy("watch-storm");
  WatchProcess w;
  startWatch(&w, root, {});
  waitForStats(w, 120, [](const nlohmann::json& j) { return j["watch"]["generation"] >= 1; });
  const std::string file = root + "/master_shader/shading_constants.h";
  const std::string text = readText(file);
  const std::string from = "#define TS_TRANSLUCENT_AMBIENT 0.05";
  const size_t at = text.find(from);
  REQUIRE(at != std::string::npos);
  for (int i = 0; i < 100; ++i) {  // 0.100 .. 0.199, one save every 10 ms
    std::string t = text;
    saveByRename(file, t.replace(at, from.size(), "#define TS_TRANSLUCENT_AMBIENT 0.1" + std::to_string(10 + i % 90)));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const FloatImage expected = expectedPicture(root);  // of the file as the last save left it
  const auto end = Clock::now() + std::chrono::seconds(180);
  bool reached = false;
  while (!reached && Clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    FloatImage now;
    std::string err;
    reached = readFloatExr(root + "/frame.exr", &now, &err) && now.rgba == expected.rgba;
  }
  INFO(w.log());
  CHECK(reached);
  const nlohmann::json j = readStats(root);
  CHECK(j["watch"]["last_error"] == "");
  CHECK(j["watch"]["reloads"] < 100);  // bursts were debounced, not one reload per save
  CHECK(waitpid(w.pid, nullptr, WNOHANG) == 0);  // still running
}

TEST_CASE("watch: a full disk in the cache folder is a warning, the blob is still used and rendering goes on") {
  const std::string root = shaderCopy("watch-diskfull");
  const std::string cache = root + "/cache";
  fs::create_directories(cache);
  // A real full file system: a 32 KiB tmpfs (too small for one blob's .bin/.h/.o), mode 0700.
  if (mount("tmpfs", cache.c_str(), "tmpfs", 0, "size=32k,mode=0700") != 0) {
    WARN("SKIPPED: cannot mount a tmpfs here (" << strerror(errno) << "); needs CAP_SYS_ADMIN");
    return;
  }
  struct Unmount {
    std::string dir;
    ~Unmount() { umount2(dir.c_str(), MNT_DETACH); }
  } unmount{cache};
  WatchProcess w;
  startWatch(&w, root, {"--reloads", "1"});
  waitForStats(w, 120, [](const nlohmann::json& j) { return j["watch"]["generation"] >= 1; });
  replaceIn(root + "/master_shader/shading_constants.h", "#define TS_TRANSLUCENT_AMBIENT 0.05",
            "#define TS_TRANSLUCENT_AMBIENT 0.25");
  REQUIRE(w.wait(300) == 0);
  INFO(w.log());
  const nlohmann::json after = readStats(root);
  CHECK(w.log().find("warning: blob not cached") != std::string::npos);
  CHECK(after["watch"]["last_error"] == "");
  CHECK(readImage(root + "/frame.exr").rgba == expectedPicture(root).rgba);
}

TEST_CASE("watch: --serve on a port in use exits with one clear message") {
  const std::string root = shaderCopy("watch-port-used");
  LoopbackPort held;
  WatchProcess w;
  startWatch(&w, root, {"--serve", "127.0.0.1:" + std::to_string(held.port)});
  CHECK(w.wait(60) == 1);
  INFO(w.log());
  CHECK(w.log().find("cannot serve on 127.0.0.1:" + std::to_string(held.port) + ": Address already in use") !=
        std::string::npos);
}

TEST_CASE("watch: --serve refuses an address other than loopback unless --serve-remote") {
  const std::string root = shaderCopy("watch-remote");
  WatchProcess w;
  startWatch(&w, root, {"--serve", "0.0.0.0:0"});
  CHECK(w.wait(60) == 1);
  INFO(w.log());
  CHECK(w.log().find("0.0.0.0 is not a loopback address") != std::string::npos);
}

TEST_CASE("watch: the live page in Chromium shows a new generation and picture, then an error over the kept picture") {
  struct stat st;
  if (stat("/usr/bin/chromium", &st) != 0) {
    WARN("SKIPPED: /usr/bin/chromium is absent (scripts/install_deps.sh installs it)");
    return;
  }
  const std::string root = shaderCopy("watch-page");
  WatchProcess w;
  startWatch(&w, root, {"--serve", "127.0.0.1:0"});
  const int port = servedPort(w, 60);
  INFO(w.log());
  REQUIRE(port > 0);
  // The start-up keys done first: every later picture then comes from the edit.
  waitForStats(w, 120, [](const nlohmann::json& j) {
    return j["watch"]["generation"] >= 1 && j["watch"]["keys_pending"] == 0 && j["catalog_generation"] == j["watch"]["generation"];
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the page's status follows the frame
  const std::string url = "http://127.0.0.1:" + std::to_string(port) + "/";
  const nlohmann::json first = nlohmann::json::parse(httpGet(port, "/status.json"));
  const std::string first_png = httpGet(port, "/frame.png");
  REQUIRE(first_png.size() > 8);
  Browser browser(url, root + "/chromium.log");
  // The page got its state from the event stream (the title is written by its script).
  waitForTitle(browser, url, "generation [0-9]+ \\| picture [0-9]+ \\| ok", 90, w);
  const uint64_t g1 = first["generation"];

  replaceIn(root + "/master_shader/shading_constants.h", "#define TS_ATT_BIAS 0.01", "#define TS_ATT_BIAS 0.5");
  // No reload by anyone: the open page shows a later generation and its picture.
  const std::string edited = waitForTitle(browser, url, "generation ([0-9]+) \\| picture ([0-9]+) \\| ok", 120, w,
                                          [&](const std::smatch& m) { return std::stoull(m[2].str()) > g1; });
  const uint64_t shown_picture = titleNumber(edited, "picture");
  const std::string edited_png = httpGet(port, "/frame.png");
  CHECK(edited_png != first_png);  // the new picture (every light 50x dimmer at its centre)
  // The views of the visualisation report come with it.
  CHECK(httpGet(port, "/view/key.png").size() > 8);

  const std::string file = root + "/master_shader/surface.inc";
  const std::string text = readText(file);
  const size_t lines_before = size_t(std::count(text.begin(), text.end(), '\n'));
  saveByRename(file, text + "#if PERM_MAT_GLASS\n#endif\n");
  const std::string broken = waitForTitle(
      browser, url, "error: master_shader/surface\\.inc:" + std::to_string(lines_before + 1) + ":", 120, w);
  const uint64_t picture_after_break = titleNumber(broken, "picture");
  CHECK(picture_after_break >= shown_picture);  // the edited source's picture, not a broken one
  const nlohmann::json status = nlohmann::json::parse(httpGet(port, "/status.json"));
  CHECK(status["picture"] == picture_after_break);
  CHECK(std::string(status["last_error"]).find("PERM_MAT_GLASS") != std::string::npos);
  CHECK(httpGet(port, "/frame.png") == edited_png);  // the previous picture stays
}

}  // namespace tileshade::test
