// build_tools/inprocess/inprocess_module.cpp — the in-process compiler module: clang's driver
// turns the very command line build-one would spawn into a CompilerInvocation, a
// CompilerInstance per call preprocesses into memory or emits the object into memory, and lld's
// ELF driver links (one link at a time). Loaded with dlopen (build_tools/inprocess_compiler.h).
#include <clang/Basic/DiagnosticOptions.h>
#include <clang/Basic/Version.h>
#include <clang/CodeGen/CodeGenAction.h>
#include <clang/Frontend/CompilerInstance.h>
#include <clang/Frontend/CompilerInvocation.h>
#include <clang/Frontend/FrontendActions.h>
#include <clang/Frontend/TextDiagnosticPrinter.h>
#include <clang/Frontend/Utils.h>
#include <lld/Common/Driver.h>
#include <llvm/ADT/SmallVector.h>
#include <llvm/Support/CrashRecoveryContext.h>
#include <llvm/Support/ErrorHandling.h>
#include <llvm/Support/TargetSelect.h>
#include <llvm/Support/raw_ostream.h>

#include <signal.h>
#include <string.h>
#include <unistd.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "build_tools/inprocess/inprocess_api.h"

LLD_HAS_DRIVER(elf)

// lld/Common/Version.h includes a Version.inc that liblld-19-dev does not ship; the function is
// liblldCommon's.
namespace lld {
std::string getLLDVersion();
}

namespace tileshade::build {
namespace {

constexpr int kFatalErrorExitCode = 70;  // as clang's cc1 exits on one (EX_SOFTWARE)

/// The signal of the first compiler crash this process recovered from (0: none; -1: a fatal error).
std::atomic<int> first_crash_signal{0};
/// What the calling thread's last preprocess or compile ended with: 0, a signal, or -1.
thread_local int last_call_crash = 0;
/// The reason of a fatal error recovered on this thread (llvm::report_fatal_error's text).
thread_local std::string fatal_reason;

/// LLVM's fatal errors (report_fatal_error: a backend that cannot select an instruction, a bad
/// option) would exit() the host. Inside a compile they unwind to its recovery context like a
/// crash; anywhere else the message is printed as LLVM's default does and the process ends.
void fatalErrorHandler(void*, const char* reason, bool) {
  if (llvm::CrashRecoveryContext* crc = llvm::CrashRecoveryContext::GetCurrent()) {
    fatal_reason = reason ? reason : "";
    crc->HandleExit(kFatalErrorExitCode);
  }
  const std::string line = std::string("LLVM ERROR: ") + (reason ? reason : "") + "\n";
  ssize_t written = ::write(2, line.data(), line.size());
  (void)written;
}

void initialiseTargets() {
  static std::once_flag once;
  std::call_once(once, [] {
    llvm::install_fatal_error_handler(fatalErrorHandler, nullptr);
    llvm::InitializeAllTargetInfos();
    llvm::InitializeAllTargets();
    llvm::InitializeAllTargetMCs();
    llvm::InitializeAllAsmPrinters();
    llvm::InitializeAllAsmParsers();
  });
}

/// -E as clang's PrintPreprocessedAction, into a string instead of the -o file.
class PreprocessToString : public clang::PreprocessorFrontendAction {
 public:
  explicit PreprocessToString(std::string* out) : out_(out) {}

 protected:
  void ExecuteAction() override {
    clang::CompilerInstance& ci = getCompilerInstance();
    llvm::raw_string_ostream os(*out_);
    clang::DoPrintPreprocessedInput(ci.getPreprocessor(), &os, ci.getPreprocessorOutputOpts());
  }

 private:
  std::string* out_;
};

/// While any thread is in a frontend call, LLVM's crash-recovery signal handlers are installed
/// (SIGSEGV, SIGILL, SIGFPE, SIGBUS, SIGABRT, SIGTRAP): a crash inside the compiler (an ICE, an
/// assertion) or a fatal error unwinds to runFrontend instead of killing the host (tileshade-build,
/// an embedder's buildCatalog). The last call out restores the host's own handlers, so between
/// compiles its dispositions are its own; a crash on another thread meanwhile finds no recovery
/// context there, and LLVM then restores those handlers and re-raises it.
class CrashRecoveryWindow {
 public:
  CrashRecoveryWindow() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (users_++ == 0) llvm::CrashRecoveryContext::Enable();
  }
  ~CrashRecoveryWindow() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (--users_ == 0) llvm::CrashRecoveryContext::Disable();
  }
  CrashRecoveryWindow(const CrashRecoveryWindow&) = delete;
  CrashRecoveryWindow& operator=(const CrashRecoveryWindow&) = delete;

 private:
  static inline std::mutex mutex_;
  static inline int users_ = 0;
};

/// The driver's job for argv as a CompilerInvocation, then `action` on a fresh CompilerInstance.
/// Nothing outlives the call: DisableFree (which the driver sets so a short-lived clang process
/// skips freeing: the AST, the module, the TargetMachine) is turned off for the frontend and code
/// generation.
/// It runs inside a llvm::CrashRecoveryContext: when the compiler crashes, what it allocated is
/// leaked and its state is unknown, so the caller stops using this process's compiler
/// (inprocess_api.h, crash_signal).
bool runFrontend(const char* const* argv, int argc, clang::FrontendAction& action,
                 std::unique_ptr<llvm::raw_pwrite_stream> output, std::string* diagnostics) {
  initialiseTargets();
  std::string text;
  llvm::raw_string_ostream diag_os(text);
  bool ok = false;
  const CrashRecoveryWindow window;
  llvm::CrashRecoveryContext crc;
  const bool finished = crc.RunSafely([&] {
    llvm::IntrusiveRefCntPtr<clang::DiagnosticOptions> driver_opts = new clang::DiagnosticOptions();
    driver_opts->ShowColors = false;
    clang::CreateInvocationOptions opts;
    opts.Diags = clang::CompilerInstance::createDiagnostics(
        driver_opts.get(), new clang::TextDiagnosticPrinter(diag_os, driver_opts.get()), true);
    opts.ProbePrecompiled = false;
    std::shared_ptr<clang::CompilerInvocation> invocation =
        clang::createInvocation(llvm::ArrayRef<const char*>(argv, size_t(argc)), opts);
    if (invocation && !opts.Diags->hasErrorOccurred()) {
      invocation->getFrontendOpts().DisableFree = false;
      invocation->getCodeGenOpts().DisableFree = false;  // else the TargetMachine is "buried" (leaked)
      invocation->getDiagnosticOpts().ShowColors = false;
      clang::CompilerInstance ci;
      ci.setInvocation(std::move(invocation));
      ci.createDiagnostics(new clang::TextDiagnosticPrinter(diag_os, &ci.getDiagnosticOpts()), true);
      ci.setVerboseOutputStream(diag_os);
      if (output) ci.setOutputStream(std::move(output));
      ok = ci.ExecuteAction(action) && !ci.getDiagnostics().hasErrorOccurred();
    }
  });
  last_call_crash = 0;
  if (!finished) {
    ok = false;
    // RetCode: 128 + the signal for a crash; kFatalErrorExitCode for a fatal error.
    const int sig = crc.RetCode > 128 ? crc.RetCode - 128 : 0;
    last_call_crash = sig ? sig : -1;
    int expected = 0;
    first_crash_signal.compare_exchange_strong(expected, last_call_crash);
    diag_os << (sig ? "clang crashed (signal " + std::to_string(sig) + ", " + strsignal(sig) + ")"
                    : "clang stopped on a fatal error (" + fatal_reason + ")")
            << " in this process\n";
    fatal_reason.clear();
  }
  diag_os.flush();
  *diagnostics = text;
  return ok;
}

bool preprocess(const char* const* argv, int argc, std::string* text, std::string* diagnostics) {
  text->clear();
  PreprocessToString action(text);
  return runFrontend(argv, argc, action, nullptr, diagnostics);
}

bool compile(const char* const* argv, int argc, std::string* object, std::string* diagnostics) {
  llvm::SmallVector<char, 0> bytes;
  bool ok;
  {
    clang::EmitObjAction action;
    ok = runFrontend(argv, argc, action, std::make_unique<llvm::raw_svector_ostream>(bytes), diagnostics);
  }
  object->assign(bytes.data(), bytes.size());
  return ok && !object->empty();
}

std::mutex link_mutex;
bool lld_can_run = true;

/// lld checks early that it can create its output (FileOutputBuffer without F_no_mmap, a temporary
/// file to remove on a signal), and the first such file makes LLVM install its signal handlers
/// for the whole process and a signal stack of its own on the calling thread. Both would change
/// the host process (watch's SIGINT; under ASan the thread's exit unmaps a stack it did not map),
/// so every signal disposition and the thread's signal stack are put back after each link. Only
/// links do this, one at a time.
class SignalStateGuard {
 public:
  SignalStateGuard() {
    for (int s = 1; s < NSIG; ++s) saved_ok_[s] = sigaction(s, nullptr, &saved_[s]) == 0;
    stack_ok_ = sigaltstack(nullptr, &stack_) == 0;
  }
  ~SignalStateGuard() {
    for (int s = 1; s < NSIG; ++s) {
      struct sigaction now {};
      if (saved_ok_[s] && sigaction(s, nullptr, &now) == 0 && !same(now, saved_[s])) sigaction(s, &saved_[s], nullptr);
    }
    stack_t now{};
    if (stack_ok_ && sigaltstack(nullptr, &now) == 0 && (now.ss_sp != stack_.ss_sp || now.ss_size != stack_.ss_size)) {
      stack_t restore = stack_;
      if (!restore.ss_sp) restore.ss_flags = SS_DISABLE;
      restore.ss_flags &= ~SS_ONSTACK;
      sigaltstack(&restore, nullptr);
    }
  }

 private:
  static bool same(const struct sigaction& a, const struct sigaction& b) {
    return a.sa_flags == b.sa_flags && ((a.sa_flags & SA_SIGINFO) ? a.sa_sigaction == b.sa_sigaction
                                                                   : a.sa_handler == b.sa_handler);
  }
  struct sigaction saved_[NSIG] {};
  bool saved_ok_[NSIG] {};
  stack_t stack_{};
  bool stack_ok_ = false;
};

bool link(const char* const* argv, int argc, std::string* diagnostics) {
  std::lock_guard<std::mutex> lock(link_mutex);
  if (!lld_can_run) {
    *diagnostics = "lld failed in a way that keeps it from running again in this process";
    return false;
  }
  std::vector<const char*> args(argv, argv + argc);
  args[0] = "ld.lld";
  std::string out, err;
  llvm::raw_string_ostream out_os(out), err_os(err);
  lld::Result r;
  {
    // Opened first, so that no compile's Enable or Disable lands between the guard's save and
    // its restore (the guard would then put back the other state): the guard saves the crash
    // handlers and restores them, and the window's end gives the host its own again.
    const CrashRecoveryWindow window;
    SignalStateGuard keep_signals;
    r = lld::lldMain(args, out_os, err_os, {{lld::Gnu, &lld::elf::link}});
  }
  lld_can_run = r.canRunAgain;
  out_os.flush();
  err_os.flush();
  *diagnostics = out + err;
  return r.retCode == 0;
}

const char* clangVersion() {
  static const std::string v = clang::getClangFullVersion();
  return v.c_str();
}

const char* lldVersion() {
  static const std::string v = lld::getLLDVersion();
  return v.c_str();
}

int crashSignal() { return first_crash_signal.load(); }
int lastCallCrash() { return last_call_crash; }

const InprocessApi kApi{kInprocessApiVersion, clangVersion, lldVersion, preprocess, compile, link,
                        crashSignal,          lastCallCrash};

}  // namespace
}  // namespace tileshade::build

extern "C" __attribute__((visibility("default"))) const tileshade::build::InprocessApi* tileshade_inprocess_api() {
  return &tileshade::build::kApi;
}
