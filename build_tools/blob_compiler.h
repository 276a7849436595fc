// build_tools/blob_compiler.h — compiles ONE permutation (key, ISA) of the master shader into a
// verified flat position-independent blob and writes its .bin, .h and .o.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "build_tools/elf_verifier.h"
#include "build_tools/inprocess_compiler.h"
#include "build_tools/toolchain.h"
#include "permutations/blob_format.h"
#include "permutations/local_store_plan.h"

namespace tileshade::build {

/// Bumped whenever the compile/link/verify recipe changes: part of every source hash.
constexpr uint32_t kBlobRecipeVersion = 2;  // 2: launcher and linker identity in the key, producer check

struct BlobCompileRequest {
  PermutationKey key;
  KernelIsa isa = KernelIsa::Avx512;
  std::string source;                 ///< master_shader/master_shader.c (or a copy)
  std::string include_dir;            ///< the directory "master_shader/..." includes resolve from
  std::string out_dir;                ///< where <stem>.bin/.h/.o/.d go
  std::vector<std::string> launcher;  ///< e.g. {"ccache"} or {"distcc"}; prefixed to the compile
  std::string cache_dir;              ///< memo of the compiler identity (optional)
  bool trust_cache = false;           ///< --trust-cache: skip the cache's owner/mode checks
  uint64_t max_image_size = 0;        ///< 0: defaultOverlayBytes()
  std::string keep_dir;               ///< when set, the .obj, .ld and .elf are kept there
  CompilePath compile_path = CompilePath::Auto;  ///< a launcher always means Driver
  bool keep_current = false;          ///< outputs already of this hash and cache address stay as they are
  std::string stem() const { return blobStem(key, isa); }
};

/// What went wrong, if anything.
enum class BlobStage : uint8_t { None, Setup, Preprocess, Compile, Verify, Link, Extract, Write };
const char* blobStageName(BlobStage s);

struct BlobCompileResult {
  BlobStage failed_stage = BlobStage::None;
  VerifyFailure verify_failure = VerifyFailure::None;
  std::string error;        ///< one paragraph naming the key, the stage and the reason
  std::string diagnostics;  ///< the tool's own output (clang's file:line:col diagnostics)
  std::string blob;         ///< the .bin bytes (header + code)
  BlobInfo info;
  double seconds = 0;
  bool ok() const { return failed_stage == BlobStage::None; }
};

/// The compile command of a request: [launcher] clang <flags> -march -D... -MD -MF dep -c src -o obj.
std::vector<std::string> blobCompileCommand(const Toolchain& tc, const BlobCompileRequest& req,
                                            const std::string& object, const std::string& depfile);

/// Preprocesses the source with the same flags and defines (clang -E -P; this also writes the
/// depfile, naming depfile_target) and hashes what the blob is built from: the preprocessed
/// text, the defines, the compiler identity, the flags, TS_KERNEL_ABI_VERSION and LAYOUT,
/// featureTableHash(), the linker script and kBlobRecipeVersion. On a preprocessing error sets
/// result->failed_stage etc. and returns false.
bool computeSourceHash(const Toolchain& tc, const BlobCompileRequest& req, const std::string& depfile,
                       const std::string& depfile_target, uint64_t* hash, BlobCompileResult* result);

/// The path a request takes: Driver with a launcher or when asked, else InProcess when the
/// module loads (Auto says once on stderr why it did not). False when InProcess was asked for
/// and is not available (*err says why).
bool resolveCompilePath(const BlobCompileRequest& req, CompilePath* path, std::string* err);

/// Where a blob of this source hash lives in the content cache: the launcher (ccache, distcc, an
/// env prefix that passes compiler options) can change what compiles, so blobs built through one
/// never serve a build without it or through another. The blob header keeps the plain hash.
/// The in-process path adds its producer (inprocessIdentity: the libraries that compiled and
/// linked), so the two paths never serve each other's blobs either.
uint64_t cacheAddress(uint64_t source_hash, const std::vector<std::string>& launcher,
                      const std::string& producer = "");
/// The producer of a request's path for cacheAddress ("" for the driver path).
bool compileProducer(const BlobCompileRequest& req, std::string* producer, std::string* err);

/// Compiles, links, verifies and extracts the blob (nothing is written to out_dir).

BlobCompileResult compileBlob(const Toolchain& tc, const BlobCompileRequest& req, uint64_t source_hash);

/// Writes <dir>/<stem>.bin, .h and .o (each atomically) for a compiled blob.
bool writeBlobOutputs(const std::string& dir, const std::string& stem, const std::string& blob,
                      const BlobInfo& info, std::string* err);

}  // namespace tileshade::build
