// build_tools/toolchain.cpp — tool discovery, kernel flags and the flat-image linker script.
#include "build_tools/toolchain.h"

#include <sys/stat.h>

#include <cstdlib>
#include <map>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

#include "build_tools/process.h"
#include "master_shader/kernel_flags.h"
#include "permutations/content_hash.h"
#include "scene/atomic_file.h"

namespace tileshade::build {

namespace {
const std::vector<std::string> kLlvmDirs = {"/usr/lib/llvm-19/bin"};
}

namespace {
/// findExecutable, memoised per process for one PATH (a build asks per blob, each search is
/// a stat per PATH directory).
std::string findTool(const std::string& name, const std::vector<std::string>& fallback = {}) {
  static std::mutex mutex;
  static std::map<std::string, std::string> known;
  const char* path_env = std::getenv("PATH");
  std::string key = name + '\n' + (path_env ? path_env : "");
  for (const std::string& d : fallback) key += '\n' + d;
  {
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = known.find(key);
    if (it != known.end()) return it->second;
  }
  const std::string found = findExecutable(name, fallback);
  std::lock_guard<std::mutex> lock(mutex);
  return known[key] = found;
}
}  // namespace

bool findToolchain(Toolchain* out, std::string* err) {
  struct Want {
    std::string* slot;
    const char* versioned;
    const char* plain;
  };
  const Want wants[] = {{&out->clang, "clang-19", "clang"},
                        {&out->lld, "ld.lld-19", "ld.lld"},
                        {&out->objcopy, "llvm-objcopy-19", "llvm-objcopy"}};
  std::string missing;
  for (const Want& w : wants) {
    // The versioned name on PATH, else LLVM 19's own directory (never another LLVM's plain name).
    // Found on PATH, the bare name is kept: distccd accepts only compiler names, not paths.
    *w.slot = findTool(w.versioned, kLlvmDirs);
    if (!w.slot->empty() && findTool(w.versioned) == *w.slot) *w.slot = w.versioned;
    if (w.slot->empty()) *w.slot = findTool(kLlvmDirs[0] + "/" + w.plain);
    if (w.slot->empty()) missing += std::string(missing.empty() ? "" : ", ") + w.versioned;
  }
  if (!missing.empty()) {
    *err = "cannot find " + missing + " on PATH or in /usr/lib/llvm-19/bin (install clang-19, lld-19 and llvm-19)";
    return false;
  }
  return true;
}

std::string findNinja() {
  std::string n = findExecutable("ninja");
  return n.empty() ? findExecutable("ninja-build") : n;
}

std::vector<std::string> kernelFlags() {
  static const char* const flags[] = TILESHADE_KERNEL_FLAGS;
  return std::vector<std::string>(std::begin(flags), std::end(flags));
}

std::vector<std::string> kernelCompileArgs(PermutationKey key, KernelIsa isa, const std::string& include_dir) {
  std::vector<std::string> a = kernelFlags();
  a.push_back(std::string("-march=") + isaMarch(isa));
  for (const std::string& d : keyToDefines(key)) a.push_back(d);
  a.push_back(std::string("-DTS_KERNEL_ENTRY=") + kBlobEntrySymbol);
  a.push_back("-I" + include_dir);
  return a;
}

namespace {

/// toolIdentity; with may_run false, only what is known in the process or memoised in cache_dir
/// (false, with err untouched, when the tool would have to be run).
bool identityOf(const std::string& clang, const std::string& cache_dir, bool may_run, std::string* out,
                std::string* err) {
  struct stat st;
  std::string memo, binary_id;
  const std::string path = findTool(clang);
  if (stat(path.c_str(), &st) == 0) {
    ContentHash h;
    h.add(path).add(uint64_t(st.st_size)).add(uint64_t(st.st_mtim.tv_sec)).add(uint64_t(st.st_mtim.tv_nsec));
    binary_id = h.hex();
  }
  // Also memoised in the process: a build without a cache directory asks each tool once.
  static std::mutex mutex;
  static std::map<std::string, std::string> known;
  if (!binary_id.empty()) {
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = known.find(binary_id);
    if (it != known.end()) return *out = it->second, true;
  }
  if (!cache_dir.empty() && !binary_id.empty()) {
    memo = cache_dir + "/tool-" + binary_id + ".txt";
    std::string e;
    if (readFileBytes(memo, 1 << 16, out, &e) && !out->empty()) {
      std::lock_guard<std::mutex> lock(mutex);
      known[binary_id] = *out;
      return true;
    }
  }
  if (!may_run) return false;
  const ProcessResult r = runProcess({clang, "--version"});
  if (r.exit_code != 0) {
    *err = "'" + clang + " --version' failed: " + r.err;
    return false;
  }
  *out = r.out;
  std::string ignored;
  if (!memo.empty()) writeBytesAtomically(memo, r.out, &ignored);  // best effort
  if (!binary_id.empty()) {
    std::lock_guard<std::mutex> lock(mutex);
    known[binary_id] = r.out;
  }
  return true;
}

}  // namespace

bool toolIdentity(const std::string& clang, const std::string& cache_dir, std::string* out, std::string* err) {
  return identityOf(clang, cache_dir, true, out, err);
}

bool toolchainIdentity(const Toolchain& tc, const std::string& cache_dir, std::string* out, std::string* err) {
  const std::string* tools[3] = {&tc.clang, &tc.lld, &tc.objcopy};
  std::string ids[3], errs[3];
  bool ok[3];
  bool all_known = true;
  for (int i = 0; i < 3; ++i) {
    ok[i] = identityOf(*tools[i], cache_dir, false, &ids[i], &errs[i]);
    all_known = all_known && ok[i];
  }
  if (!all_known) {
    // The unknown tools are asked at once: on a cold cache each answer is a `--version` process
    // (about 0.07 s), and the first blob of a build waits for all three. A thread that cannot be
    // started leaves its tool to this one.
    auto ask = [&](int i) {
      try {
        ok[i] = toolIdentity(*tools[i], cache_dir, &ids[i], &errs[i]);
      } catch (const std::exception& e) {
        ok[i] = false;
        errs[i] = std::string("cannot ask ") + *tools[i] + " for its version: " + e.what();
      }
    };
    std::vector<std::thread> others;
    others.reserve(3);
    int mine = -1;
    for (int i = 0; i < 3; ++i) {
      if (ok[i]) continue;
      if (mine < 0) {
        mine = i;
        continue;
      }
      try {
        others.emplace_back(ask, i);
      } catch (const std::system_error&) {
        ask(i);
      }
    }
    ask(mine);
    for (std::thread& t : others) t.join();
  }
  for (int i = 0; i < 3; ++i)
    if (!ok[i]) return *err = errs[i], false;
  *out = "clang: " + ids[0] + "\nld.lld: " + ids[1] + "\nllvm-objcopy: " + ids[2];
  return true;
}

std::string compilerProducerLine(const std::string& identity) {
  std::string first = identity.substr(0, identity.find('\n'));
  if (first.rfind("clang: ", 0) == 0) first = first.substr(7);
  return first;
}

std::string flatImageLinkerScript() {
  return std::string("/* tileshade flat position-independent image (build_tools/toolchain.cpp) */\n"
                     "ENTRY(") + kBlobEntrySymbol + ")\n"
         "SECTIONS {\n"
         "  . = 0;\n"
         "  .text : { *(.text." + kBlobEntrySymbol + ") *(.text .text.*) }\n"
         "  .rodata : { *(.rodata .rodata.*) }\n"
         "  /DISCARD/ : { *(.dynsym) *(.dynstr) *(.hash) *(.gnu.hash) *(.dynamic) *(.interp)\n"
         "                *(.comment) *(.note*) *(.eh_frame) *(.eh_frame_hdr) *(.llvm_addrsig) }\n"
         "}\n";
}

}  // namespace tileshade::build
