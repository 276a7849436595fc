// build_tools/compile_server.h — the `server` compile path: clang's and lld's libraries in a
// persistent child process (`tileshade-build compile-server`), one per builder thread. It compiles
// as fast as the in-process path (LLVM is loaded once, not per blob) and isolates like the driver
// path: a compiler that crashes or hangs kills only the child, the key is refused with the reason,
// and the next request starts a fresh child.
#pragma once
#include <string>
#include <vector>

#include "build_tools/toolchain.h"

namespace tileshade::build {

/// The three tool runs of a blob build (build_tools/inprocess/inprocess_api.h).
enum class CompileServerOp : uint8_t { Preprocess, Compile, Link };

/// A compile call still running after this is a hung compiler: the child is killed. A blob's
/// -O3 compile takes about 0.2 s on this machine's class of processor.
constexpr double kCompileServerCallSeconds = 60.0;

/// One child process and the socket to it. Not thread-safe: each builder thread has its own
/// (threadCompileServer()).
class CompileServer {
 public:
  explicit CompileServer(std::vector<std::string> command) : command_(std::move(command)) {}
  ~CompileServer() { stop(); }
  CompileServer(const CompileServer&) = delete;
  CompileServer& operator=(const CompileServer&) = delete;

  /// Starts the child unless it runs, and checks that its libraries are this machine's clang-19
  /// and ld.lld-19 (sameCompilerVersions). *err says what failed (the child's own message when
  /// it could not load the module).
  bool start(const Toolchain& tc, const std::string& cache_dir, std::string* err);
  /// Runs one tool command line (argv[0] the clang binary, as inprocessCompile takes it) in the
  /// child. True when the tool succeeded. When it fails, *diagnostics holds its text and *err is
  /// empty; when the child died, timed out or the socket broke, *err says so (signal, the first
  /// lines of the child's stderr) and the child is gone (the next start() makes a new one).
  bool call(CompileServerOp op, const std::vector<std::string>& argv, std::string* output,
            std::string* diagnostics, std::string* err, double seconds = kCompileServerCallSeconds);
  /// Ends the child (closes its socket, then SIGKILL after a short grace) and reaps it.
  void stop();
  bool running() const { return pid_ > 0; }
  int pid() const { return pid_; }
  /// Children started so far (1 + restarts after crashes).
  unsigned starts() const { return starts_; }

 private:
  bool spawn(std::string* err);
  /// Reads one frame, draining the child's stderr meanwhile; false on EOF, error or deadline.
  bool receive(std::vector<std::string>* frame, double seconds, bool* timed_out);
  /// The child is gone or must go: reaps it and describes how it ended.
  std::string bury(const std::string& during, bool timed_out, double seconds);

  std::vector<std::string> command_;
  int pid_ = -1;
  int socket_ = -1;   ///< our end of the socketpair (requests out, replies in)
  int stderr_ = -1;   ///< the child's stderr
  std::string stderr_text_;
  bool checked_ = false;
  unsigned starts_ = 0;
};

/// The command that answers compile-server: the tileshade-build beside this executable (or the
/// build tree's), else this executable.
std::vector<std::string> compileServerCommand();
/// This thread's server (made on first use with compileServerCommand(), ended with the thread).
CompileServer& threadCompileServer();

/// The child: `compile-server`. Loads the in-process module, says its libraries' versions, then
/// serves requests on file descriptor 3 until the parent closes it.
int runCompileServerCommand(const std::vector<std::string>& argv, const std::string& program);

}  // namespace tileshade::build
