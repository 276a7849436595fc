// build_tools/compile_server.cpp — the compile server child and its parent-side connection: frames
// of strings over a socketpair, a deadline per call, and a report of how a dead child ended.
#include "build_tools/compile_server.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <iostream>
#include <thread>

#include "build_tools/inprocess_compiler.h"
#include "build_tools/process.h"

namespace tileshade::build {

namespace {

using Clock = std::chrono::steady_clock;
constexpr int kServerFd = 3;                    // the child's end of the socketpair
constexpr uint64_t kMaxString = 256ull << 20;   // an object or preprocessed text is far smaller
constexpr size_t kStderrKept = 8192;            // of the child's stderr, for the report of a crash

const char* opName(CompileServerOp op) {
  switch (op) {
    case CompileServerOp::Preprocess: return "preprocess";
    case CompileServerOp::Compile: return "compile";
    case CompileServerOp::Link: return "link";
  }
  return "?";
}

/// A frame: u32 count, then per string a u64 length and its bytes.
std::string encodeFrame(const std::vector<std::string>& strings) {
  std::string f;
  const uint32_t n = uint32_t(strings.size());
  f.append(reinterpret_cast<const char*>(&n), sizeof n);
  for (const std::string& s : strings) {
    const uint64_t len = s.size();
    f.append(reinterpret_cast<const char*>(&len), sizeof len);
    f += s;
  }
  return f;
}

/// Parses a whole frame from the front of buf (its length into *used): 1 done, 0 more bytes
/// needed, -1 malformed.
int decodeFrame(const std::string& buf, std::vector<std::string>* strings, size_t* used) {
  size_t at = 0;
  uint32_t n = 0;
  if (buf.size() < sizeof n) return 0;
  memcpy(&n, buf.data(), sizeof n);
  at = sizeof n;
  if (n > 1u << 16) return -1;
  strings->clear();
  for (uint32_t i = 0; i < n; ++i) {
    uint64_t len = 0;
    if (buf.size() - at < sizeof len) return 0;
    memcpy(&len, buf.data() + at, sizeof len);
    at += sizeof len;
    if (len > kMaxString) return -1;
    if (buf.size() - at < len) return 0;
    strings->emplace_back(buf.data() + at, size_t(len));
    at += size_t(len);
  }
  *used = at;
  return 1;
}

bool sendAll(int fd, const std::string& bytes) {
  size_t at = 0;
  while (at < bytes.size()) {
    const ssize_t n = send(fd, bytes.data() + at, bytes.size() - at, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    at += size_t(n);
  }
  return true;
}

/// The child's blocking read of one frame; false at EOF (the parent closed or died).
bool readFrameBlocking(int fd, std::vector<std::string>* frame) {
  static std::string buf;
  char chunk[65536];
  for (;;) {
    size_t used = 0;
    const int d = decodeFrame(buf, frame, &used);
    if (d < 0) return false;
    if (d > 0) {
      buf.erase(0, used);
      return true;
    }
    const ssize_t n = recv(fd, chunk, sizeof chunk, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    buf.append(chunk, size_t(n));
  }
}

std::string firstLines(const std::string& text, size_t lines) {
  size_t end = 0;
  for (size_t i = 0; i < lines && end < text.size(); ++i) {
    const size_t nl = text.find('\n', end);
    end = nl == std::string::npos ? text.size() : nl + 1;
  }
  std::string s = text.substr(0, end);
  for (char& c : s)
    if (c == '\n') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

}  // namespace

bool CompileServer::spawn(std::string* err) {
  int sv[2], errpipe[2];
  if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0)
    return *err = std::string("socketpair: ") + strerror(errno), false;
  if (pipe2(errpipe, O_CLOEXEC) != 0) {
    close(sv[0]);
    close(sv[1]);
    return *err = std::string("pipe: ") + strerror(errno), false;
  }
  std::vector<char*> args;
  for (const std::string& a : command_) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    for (int fd : {sv[0], sv[1], errpipe[0], errpipe[1]}) close(fd);
    return *err = std::string("fork: ") + strerror(errno), false;
  }
  if (pid == 0) {  // async-signal-safe calls only
    // The child ends with the thread that started it (and so with the process), even on SIGKILL.
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);
    setpgid(0, 0);  // its own group: a kill reaches anything it started, a terminal's ^C does not
    const rlimit core{0, 0};
    setrlimit(RLIMIT_CORE, &core);
    const int devnull = open("/dev/null", O_RDWR);
    if (devnull >= 0) {
      dup2(devnull, 0);
      dup2(devnull, 1);
    }
    dup2(errpipe[1], 2);
    dup2(sv[1], kServerFd);  // dup2 clears close-on-exec on the copy
    execv(args[0], args.data());
    _exit(127);
  }
  setpgid(pid, pid);  // as the child does: whichever runs first, the group exists before any kill
  close(sv[1]);
  close(errpipe[1]);
  pid_ = pid;
  socket_ = sv[0];
  stderr_ = errpipe[0];
  stderr_text_.clear();
  checked_ = false;
  ++starts_;
  return true;
}

bool CompileServer::receive(std::vector<std::string>* frame, double seconds, bool* timed_out) {
  *timed_out = false;
  const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
  std::string buf;
  char chunk[65536];
  for (;;) {
    size_t used = 0;  // one reply per request: nothing follows the frame
    const int d = decodeFrame(buf, frame, &used);
    if (d != 0) return d > 0;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) return *timed_out = true, false;
    pollfd fds[2] = {{socket_, POLLIN, 0}, {stderr_, POLLIN, 0}};
    const int n = poll(fds, stderr_ >= 0 ? 2 : 1, int(std::min<long long>(left, 1000)));
    if (n < 0 && errno != EINTR) return false;
    if (n <= 0) continue;
    if (stderr_ >= 0 && (fds[1].revents & (POLLIN | POLLHUP | POLLERR))) {
      const ssize_t got = read(stderr_, chunk, sizeof chunk);
      if (got > 0) {
        if (stderr_text_.size() < kStderrKept) stderr_text_.append(chunk, size_t(got));
      } else if (got == 0 || errno != EINTR) {
        close(stderr_);
        stderr_ = -1;
      }
    }
    if (fds[0].revents & (POLLIN | POLLHUP | POLLERR)) {
      const ssize_t got = recv(socket_, chunk, sizeof chunk, 0);
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) return false;
      buf.append(chunk, size_t(got));
    }
  }
}

std::string CompileServer::bury(const std::string& during, bool timed_out, double seconds) {
  if (timed_out) {
    kill(-pid_, SIGKILL);
    kill(pid_, SIGKILL);
  }
  if (socket_ >= 0) close(socket_);
  socket_ = -1;
  int status = 0;
  const auto give_up = Clock::now() + std::chrono::seconds(2);
  pid_t w = 0;
  while ((w = waitpid(pid_, &status, WNOHANG)) == 0 && Clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  if (w == 0) {  // alive but not answering: a broken reply
    kill(-pid_, SIGKILL);
    kill(pid_, SIGKILL);
    waitpid(pid_, &status, 0);
  }
  if (stderr_ >= 0) {  // what it said before it ended (a process it started may hold the pipe open)
    fcntl(stderr_, F_SETFL, fcntl(stderr_, F_GETFL) | O_NONBLOCK);
    char chunk[4096];
    ssize_t got;
    while (stderr_text_.size() < kStderrKept && (got = read(stderr_, chunk, sizeof chunk)) > 0)
      stderr_text_.append(chunk, size_t(got));
    close(stderr_);
    stderr_ = -1;
  }
  pid_ = -1;
  std::string how;
  if (timed_out) {
    how = "did not finish within " + std::to_string(int(seconds)) + " s (killed)";
  } else if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    how = "died of signal " + std::to_string(sig) + (sigabbrev_np(sig) ? std::string(" (SIG") + sigabbrev_np(sig) + ")" : "");
  } else if (WIFEXITED(status)) {
    how = "exited with status " + std::to_string(WEXITSTATUS(status));
  } else {
    how = "stopped answering";
  }
  std::string said = firstLines(stderr_text_, 3);
  return "the compile server (" + command_[0] + ") " + how + " during " + during + (said.empty() ? "" : ": " + said);
}

bool CompileServer::start(const Toolchain& tc, const std::string& cache_dir, std::string* err) {
  if (pid_ > 0 && checked_) return true;
  if (pid_ <= 0 && !spawn(err)) return false;
  std::vector<std::string> hello;
  bool timed_out = false;
  if (!receive(&hello, 30.0, &timed_out)) return *err = bury("its start", timed_out, 30.0), false;
  if (hello.size() == 2 && hello[0] == "error") {
    *err = hello[1];
    bury("its start", false, 0);
    return false;
  }
  std::string clang_line, lld_line;
  if (hello.size() != 3 || hello[0] != "ready") {
    *err = "the compile server (" + command_[0] + ") did not introduce itself";
    bury("its start", false, 0);
    return false;
  }
  if (!toolVersionLine(tc.clang, cache_dir, &clang_line, err) || !toolVersionLine(tc.lld, cache_dir, &lld_line, err) ||
      !sameCompilerVersions(clang_line, lld_line, hello[1], hello[2], err)) {
    bury("its start", false, 0);
    return false;
  }
  checked_ = true;
  return true;
}

bool CompileServer::call(CompileServerOp op, const std::vector<std::string>& argv, std::string* output,
                         std::string* diagnostics, std::string* err, double seconds) {
  err->clear();
  if (pid_ <= 0 || !checked_) return *err = "the compile server is not running", false;
  std::vector<std::string> request = {opName(op)};
  request.insert(request.end(), argv.begin(), argv.end());
  std::vector<std::string> reply;
  bool timed_out = false;
  const std::string during = std::string("the ") + opName(op) + " of " + (argv.empty() ? "?" : argv.back());
  if (!sendAll(socket_, encodeFrame(request)) || !receive(&reply, seconds, &timed_out) || reply.size() != 3) {
    *err = bury(during, timed_out, seconds);
    return false;
  }
  *output = std::move(reply[1]);
  *diagnostics = std::move(reply[2]);
  return reply[0] == "ok";
}

void CompileServer::stop() {
  if (pid_ <= 0) return;
  close(socket_);  // the child reads EOF and exits
  socket_ = -1;
  bury("its stop", false, 0);
}

std::vector<std::string> compileServerCommand() { return {buildToolExecutable(), "compile-server"}; }

CompileServer& threadCompileServer() {
  thread_local CompileServer server(compileServerCommand());
  return server;
}

int runCompileServerCommand(const std::vector<std::string>& argv, const std::string& program) {
  if (!argv.empty()) {
    const bool help = argv[0] == "--help" || argv[0] == "-h";
    (help ? std::cout : std::cerr)
        << "usage: " << program << " compile-server\n"
        << "Serves preprocess, compile and link requests with clang's and lld's libraries on file\n"
           "descriptor 3 (a socket from its parent; `watch --compile-path server`). Not for direct use.\n";
    return help ? 0 : 2;
  }
  struct stat st{};
  if (fstat(kServerFd, &st) != 0 || !S_ISSOCK(st.st_mode)) {
    std::cerr << program << " compile-server: file descriptor 3 is not open on a socket (it is started by its parent)\n";
    return 2;
  }
  std::string clang, lld, err;
  if (!inprocessLibraryVersions(&clang, &lld, &err)) {
    sendAll(kServerFd, encodeFrame({"error", err}));
    return 1;
  }
  if (!sendAll(kServerFd, encodeFrame({"ready", clang, lld}))) return 1;
  std::vector<std::string> request;
  while (readFrameBlocking(kServerFd, &request)) {
    if (request.empty()) return 1;
    const std::string op = request[0];
    request.erase(request.begin());
    std::string output, diagnostics;
    bool ok = false;
    if (op == "preprocess") ok = inprocessPreprocess(request, &output, &diagnostics);
    else if (op == "compile") ok = inprocessCompile(request, &output, &diagnostics);
    else if (op == "link") ok = inprocessLink(request, &diagnostics);
    else diagnostics = "unknown request '" + op + "'";
    // A crash the library recovered from leaves its state unknown: this child ends as a crashing
    // compiler would, and the parent reports it and starts a fresh one for the next blob.
    if (const int sig = inprocessCrashSignal()) {
      // The crash first: the parent quotes only the first lines of this child's stderr.
      std::cerr << (sig > 0 ? "clang crashed in the compile server (signal " + std::to_string(sig) + ", " +
                                  strsignal(sig) + ")\n"
                            : std::string("clang stopped on a fatal error in the compile server\n"))
                << diagnostics;
      if (sig > 0) {
        signal(sig, SIG_DFL);
        raise(sig);
      }
      _exit(70);
    }
    if (!sendAll(kServerFd, encodeFrame({ok ? "ok" : "failed", output, diagnostics}))) return 1;
  }
  return 0;
}

}  // namespace tileshade::build
