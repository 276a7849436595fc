// tests/test_contracts.cpp — TS_ASSERT stops the process with the contract and its place, and
// TS_DASSERT is checked exactly in the builds that check contracts (permutations/contracts.h).
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <string>

#include <catch2/catch.hpp>

#include "permutations/contracts.h"

namespace {

struct ChildEnd {
  int signal = 0;     ///< the signal that ended it (0: it exited)
  int exit_code = 0;  ///< its exit status when it exited
  std::string text;   ///< what it wrote to stderr
};

/// Runs `body` in a forked child with stderr captured; the child exits 0 after `body`.
template <typename Body>
ChildEnd inChild(Body body) {
  int fds[2];
  REQUIRE(pipe(fds) == 0);
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    dup2(fds[1], STDERR_FILENO);
    close(fds[0]);
    body();
    _exit(0);
  }
  close(fds[1]);
  std::string text;
  char buf[512];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) text.append(buf, size_t(n));
  close(fds[0]);
  int status = 0;
  REQUIRE(waitpid(pid, &status, 0) == pid);
  return {WIFSIGNALED(status) ? WTERMSIG(status) : 0, WIFEXITED(status) ? WEXITSTATUS(status) : 0, text};
}

}  // namespace

TEST_CASE("contracts: a violated TS_ASSERT aborts with the condition, the file and the line") {
  volatile int two = 2;
  const int line = __LINE__ + 1;
  const ChildEnd end = inChild([&] { TS_ASSERT(two + 1 == 4); });
  const std::string& text = end.text;
  // abort(): SIGABRT, or under ThreadSanitizer (which intercepts it) a non-zero exit; never the
  // child's own exit 0 after the body.
  CHECK((end.signal == SIGABRT || (end.signal == 0 && end.exit_code != 0)));
  CHECK(text.find("contract 'two + 1 == 4' violated") != std::string::npos);
  CHECK(text.find("test_contracts.cpp:" + std::to_string(line)) != std::string::npos);
}

TEST_CASE("contracts: a TS_ASSERT that holds lets the program go on") {
  volatile int two = 2;
  const ChildEnd end = inChild([&] { TS_ASSERT(two + 1 == 3); });
  CHECK(end.signal == 0);
  CHECK(end.exit_code == 0);
  CHECK(end.text.empty());
}

TEST_CASE("contracts: TS_DASSERT evaluates its condition only in builds that check contracts") {
  int evaluated = 0;
  TS_DASSERT(++evaluated > 0);
#if TILESHADE_CHECK_CONTRACTS
  CHECK(evaluated == 1);
#else
  CHECK(evaluated == 0);  // Release: not even evaluated (no cost on hot paths)
#endif
}
