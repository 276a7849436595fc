// tests/test_blob_distcc.cpp — distributed compiles: a real distccd on 127.0.0.1 builds a small
// key set through `--launcher distcc`; the blobs must equal a local build byte for byte.
#include <catch2/catch.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <thread>

#include "tests/build_test_helpers.h"
#include "tests/support/temp_dir.h"

namespace tileshade::test {
namespace {

int freePort() {
  const int s = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a);
  getsockname(s, reinterpret_cast<sockaddr*>(&a), &len);
  close(s);
  return ntohs(a.sin_port);
}

bool canConnect(int port) {
  const int s = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(uint16_t(port));
  const bool ok = connect(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  close(s);
  return ok;
}

/// distccd in the foreground (--no-detach) in its own process group; stopped by the destructor.
class DistccDaemon {
 public:
  DistccDaemon(const std::string& distccd, int port, const std::string& log) {
    const std::string port_s = std::to_string(port), log_opt = "--log-file=" + log;
    pid_ = fork();
    if (pid_ == 0) {
      setpgid(0, 0);
      execl(distccd.c_str(), distccd.c_str(), "--daemon", "--no-detach", "--allow", "127.0.0.1", "--listen",
            "127.0.0.1", "--port", port_s.c_str(), "--jobs", "2", log_opt.c_str(), "--log-level=info",
            static_cast<char*>(nullptr));
      _exit(127);
    }
    if (pid_ > 0) setpgid(pid_, pid_);
  }
  ~DistccDaemon() {
    if (pid_ <= 0) return;
    kill(pid_, SIGTERM);
    kill(-pid_, SIGTERM);  // its workers, in the group it leads
    for (int i = 0; i < 50 && waitpid(pid_, nullptr, WNOHANG) == 0; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    kill(-pid_, SIGKILL);  // no-op when all are gone
    waitpid(pid_, nullptr, 0);
  }
  bool started() const { return pid_ > 0; }
  bool running() const { return pid_ > 0 && waitpid(pid_, nullptr, WNOHANG) == 0; }

 private:
  pid_t pid_ = -1;
};

/// Sets environment variables for the scope (the build tool's child processes inherit them).
class ScopedEnv {
 public:
  void set(const char* name, const std::string& value) {
    const char* old = std::getenv(name);
    saved_.push_back({name, old ? std::optional<std::string>(old) : std::nullopt});
    setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    for (auto it = saved_.rbegin(); it != saved_.rend(); ++it)
      it->second ? setenv(it->first, it->second->c_str(), 1) : unsetenv(it->first);
  }

 private:
  std::vector<std::pair<const char*, std::optional<std::string>>> saved_;
};

}  // namespace

TEST_CASE("distcc: blobs compiled by a local distccd equal a local build byte for byte") {
  const std::string distccd = build::findExecutable("distccd", {"/usr/sbin", "/usr/bin"});
  if (distccd.empty() || build::findExecutable("distcc").empty())
    FAIL("distcc/distccd not found: .ci/run must install distcc (scripts/install_deps.sh lists it)");
  const std::string dir = scratchDir("build-distcc");
  // distccd drops root privileges (to user distcc/nobody): its log must be writable by anyone.
  // The log lives under /tmp: the clone's own path may not be traversable by that user.
  const ::test::TempDir log_home("ts-distccd");  // removed when the test ends
  REQUIRE(log_home.ok());
  const std::string log_dir = log_home.path(), log = log_dir + "/distccd.log";
  std::filesystem::create_directories(dir + "/distcc-state");
  chmod(dir.c_str(), 0777);
  chmod(log_dir.c_str(), 0777);
  writeText(log, "");
  chmod(log.c_str(), 0666);
  writeText(dir + "/keys.txt", "MatStandard|LightPoint|DiffuseOnlyLights\nMatStandard|LightPoint|DiffuseOnlyLights|Sky\n");
  const std::vector<std::string> common = {"build", "--keys", dir + "/keys.txt", "--isa", "avx512", "--spec", "exact",
                                           "-j", "2"};

  const int port = freePort();
  build::ProcessResult remote;
  {
    DistccDaemon daemon(distccd, port, log);
    REQUIRE(daemon.started());
    for (int i = 0; i < 250 && !canConnect(port); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    INFO(readText(log));
    REQUIRE(canConnect(port));
    ScopedEnv env;
    env.set("DISTCC_HOSTS", "127.0.0.1:" + std::to_string(port) + "/2");
    env.set("DISTCC_FALLBACK", "0");           // never compile locally behind our back
    env.set("DISTCC_SKIP_LOCAL_RETRY", "1");
    env.set("DISTCC_DIR", dir + "/distcc-state");
    std::vector<std::string> args = common;
    for (const char* a : {"--launcher", "distcc", "--no-cache", "--out"}) args.push_back(a);
    args.push_back(dir + "/remote");
    remote = runBuildTool(args);
    CHECK(daemon.running());
  }
  INFO(remote.out << remote.err << "\ndistccd log:\n" << readText(log));
  REQUIRE(remote.exit_code == 0);
  // Three compiles (two keys + the übershader) went through the daemon.
  const std::string text = readText(log);
  size_t ok = 0;
  for (size_t at = text.find("COMPILE_OK"); at != std::string::npos; at = text.find("COMPILE_OK", at + 1)) ++ok;
  CHECK(ok == 3);

  std::vector<std::string> args = common;
  for (const char* a : {"--no-cache", "--out"}) args.push_back(a);
  args.push_back(dir + "/local");
  const auto local = runBuildTool(args);
  REQUIRE(local.exit_code == 0);
  for (const char* stem : {"k0241.avx512", "k4241.avx512", "k7fff.avx512"}) {
    INFO(stem);
    const std::string a = readText(dir + "/remote/" + stem + ".bin"), b = readText(dir + "/local/" + stem + ".bin");
    CHECK(!a.empty());
    CHECK(a == b);
  }
}

}  // namespace tileshade::test
