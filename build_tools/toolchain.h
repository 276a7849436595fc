// build_tools/toolchain.h — the kernel toolchain (clang-19, ld.lld-19, llvm-objcopy-19) and the
// exact command lines of a permutation compile.
#pragma once
#include <string>
#include <vector>

#include "permutations/kernel_isa.h"
#include "permutations/permutation_key.h"

namespace tileshade::build {

struct Toolchain {
  std::string clang;    ///< clang-19
  std::string lld;      ///< ld.lld-19
  std::string objcopy;  ///< llvm-objcopy-19
};

/// Finds the three tools on PATH or in /usr/lib/llvm-19/bin; *err names any that is missing.
bool findToolchain(Toolchain* out, std::string* err);
/// ninja on PATH (ninja or ninja-build); empty when missing.
std::string findNinja();

/// TILESHADE_KERNEL_FLAGS of master_shader/CMakeLists.txt (via the generated kernel_flags.h).
std::vector<std::string> kernelFlags();

/// The entry symbol every blob exports.
constexpr const char* kBlobEntrySymbol = "ts_shade_subtile";

/// flags, -march=<isa>, -D<macro>=0|1 for every feature, -DTS_KERNEL_ENTRY=..., -I<include_dir>.
std::vector<std::string> kernelCompileArgs(PermutationKey key, KernelIsa isa, const std::string& include_dir);

/// `TOOL --version` output, memoised in cache_dir (when not empty) by the tool binary's path, size
/// and modification time, so that build-one does not run it per key.
bool toolIdentity(const std::string& tool, const std::string& cache_dir, std::string* out, std::string* err);
/// The identity of the whole toolchain that shapes a blob: clang, ld.lld and llvm-objcopy
/// (each `--version`), part of every cache key.
bool toolchainIdentity(const Toolchain& tc, const std::string& cache_dir, std::string* out, std::string* err);
/// The first line of clang's identity, as clang writes it into an object's .comment section
/// ("Debian clang version 19.1.7 (3~deb12u1)"), to check who compiled a remote (distcc) object.
std::string compilerProducerLine(const std::string& clang_identity);

/// The linker script of a flat image: the entry function first in .text, then .rodata, at
/// address 0; dynamic-linking, note, comment and unwind sections discarded. Anything else
/// (.data, .bss, .got, TLS) is left for the verifier to find and refuse.
std::string flatImageLinkerScript();

}  // namespace tileshade::build
