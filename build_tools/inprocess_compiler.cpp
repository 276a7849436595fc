// build_tools/inprocess_compiler.cpp — finding and dlopen'ing the compiler module, its identity
// and version check, and the calls into it.
#include "build_tools/inprocess_compiler.h"

#include <dlfcn.h>
#include <sys/stat.h>

#include <filesystem>
#include <mutex>

#include "build_tools/inprocess/inprocess_api.h"
#include "build_tools/process.h"

namespace tileshade::build {

namespace fs = std::filesystem;

namespace {

constexpr const char* kModuleFile = "libts_inprocess_compiler.so";

struct Loaded {
  bool tried = false;
  const InprocessApi* api = nullptr;
  std::string error;
};
std::mutex load_mutex;
Loaded loaded;  // under load_mutex until api is set, then read-only

/// dlopen of the first module candidate; never closed (LLVM's global state lives until exit).
const InprocessApi* openModule(std::string* err) {
  const std::string path = inprocessModulePath();
  if (path.empty()) {
    *err = "no in-process compiler module " + std::string(kModuleFile) + " (looked in";
    for (const std::string& c : inprocessModuleCandidates()) *err += " " + c;
    *err += ")";
    return nullptr;
  }
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    *err = "cannot load the in-process compiler " + path + ": " + dlerror();
    return nullptr;
  }
  auto entry = reinterpret_cast<InprocessApiEntry>(dlsym(handle, kInprocessApiSymbol));
  const InprocessApi* api = entry ? entry() : nullptr;
  if (!api || api->version != kInprocessApiVersion) {
    *err = path + " is not a tileshade compiler module of interface version " + std::to_string(kInprocessApiVersion);
    return nullptr;
  }
  return api;
}


std::string fileIdentity(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) return path + " (missing)";
  return path + " " + std::to_string(st.st_size) + " " + std::to_string(st.st_mtim.tv_sec) + "." +
         std::to_string(st.st_mtim.tv_nsec);
}

std::vector<const char*> cArgs(const std::vector<std::string>& argv) {
  std::vector<const char*> a;
  for (const std::string& s : argv) a.push_back(s.c_str());
  return a;
}

}  // namespace

bool toolVersionLine(const std::string& tool, const std::string& cache_dir, std::string* line, std::string* err) {
  std::string identity;
  if (!toolIdentity(tool, cache_dir, &identity, err)) return false;
  *line = identity.substr(0, identity.find('\n'));
  return true;
}

const char* compilePathName(CompilePath p) {
  switch (p) {
    case CompilePath::Auto: return "auto";
    case CompilePath::Driver: return "driver";
    case CompilePath::InProcess: return "inprocess";
    case CompilePath::Server: return "server";
  }
  return "?";
}

bool parseCompilePath(const std::string& name, CompilePath* out) {
  for (CompilePath p : {CompilePath::Auto, CompilePath::Driver, CompilePath::InProcess, CompilePath::Server})
    if (name == compilePathName(p)) return *out = p, true;
  return false;
}

std::vector<std::string> inprocessModuleCandidates() {
  std::vector<std::string> c;
  const fs::path exe = selfExecutable();
  if (!exe.empty())
    c.push_back((exe.parent_path() / TS_INPROCESS_MODULE_INSTALL_DIR / kModuleFile).lexically_normal().string());
  c.push_back(TS_INPROCESS_MODULE_BUILD_PATH);
  return c;
}

std::string inprocessModulePath() {
  // Once per process: the module a process loads is the first it finds, and stays loaded.
  static const std::string path = [] {
    for (const std::string& c : inprocessModuleCandidates()) {
      std::error_code ec;
      if (fs::is_regular_file(c, ec)) return c;
    }
    return std::string();
  }();
  return path;
}

bool inprocessProducer(std::string* producer, std::string* err) {
  const std::string module = inprocessModulePath();
  if (module.empty()) {
    *err = "no in-process compiler module " + std::string(kModuleFile);
    return false;
  }
  // Once per process, like the module itself (the libraries it loaded stay loaded).
  static const std::string identity = "inprocess\nmodule: " + fileIdentity(module) + "\nlibclang-cpp: " +
                                      fileIdentity(TS_LIBCLANG_CPP_PATH) + "\nlibLLVM: " + fileIdentity(TS_LIBLLVM_PATH);
  *producer = identity;
  return true;
}

namespace {
const InprocessApi* openOnce(std::string* err) {
  std::lock_guard<std::mutex> lock(load_mutex);
  if (!loaded.tried) {
    loaded.tried = true;
    loaded.api = openModule(&loaded.error);
  }
  if (!loaded.api) *err = loaded.error;
  return loaded.api;
}
}  // namespace

bool inprocessLibraryVersions(std::string* clang, std::string* lld, std::string* err) {
  const InprocessApi* api = openOnce(err);
  if (!api) return false;
  *clang = api->clang_version();
  *lld = api->lld_version();
  return true;
}

bool sameCompilerVersions(const std::string& clang_binary_line, const std::string& lld_binary_line,
                          const std::string& lib_clang, const std::string& lib_lld, std::string* err) {
  // `clang-19 --version` prints getClangFullVersion() as its first line; `ld.lld-19 --version`
  // prints getLLDVersion() and " (compatible with GNU linkers)".
  if (clang_binary_line != lib_clang)
    return *err = "the in-process compiler is '" + lib_clang + "' but clang-19 is '" + clang_binary_line +
                  "': blobs must come from the compiler of the host's übershaders (use --compile-path driver)",
           false;
  if (lld_binary_line != lib_lld && lld_binary_line.rfind(lib_lld + " (", 0) != 0)
    return *err = "the in-process linker is '" + lib_lld + "' but ld.lld-19 is '" + lld_binary_line +
                  "' (use --compile-path driver)",
           false;
  return true;
}

bool loadInprocessCompiler(const Toolchain& tc, const std::string& cache_dir, std::string* err) {
  std::string lib_clang, lib_lld, clang_line, lld_line;
  return inprocessLibraryVersions(&lib_clang, &lib_lld, err) && toolVersionLine(tc.clang, cache_dir, &clang_line, err) &&
         toolVersionLine(tc.lld, cache_dir, &lld_line, err) &&
         sameCompilerVersions(clang_line, lld_line, lib_clang, lib_lld, err);
}

bool inprocessPreprocess(const std::vector<std::string>& argv, std::string* text, std::string* diagnostics) {
  const std::vector<const char*> a = cArgs(argv);
  return loaded.api->preprocess(a.data(), int(a.size()), text, diagnostics);
}

bool inprocessCompile(const std::vector<std::string>& argv, std::string* object, std::string* diagnostics) {
  const std::vector<const char*> a = cArgs(argv);
  return loaded.api->compile(a.data(), int(a.size()), object, diagnostics);
}

bool inprocessLink(const std::vector<std::string>& argv, std::string* diagnostics) {
  const std::vector<const char*> a = cArgs(argv);
  return loaded.api->link(a.data(), int(a.size()), diagnostics);
}

int inprocessCrashSignal() {
  std::lock_guard<std::mutex> lock(load_mutex);
  return loaded.api ? loaded.api->crash_signal() : 0;
}

int inprocessLastCallCrash() {
  std::lock_guard<std::mutex> lock(load_mutex);
  return loaded.api ? loaded.api->last_call_crash() : 0;
}

}  // namespace tileshade::build
