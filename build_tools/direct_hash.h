// build_tools/direct_hash.h — the cache's "direct mode" (after ccache): a manifest keyed by the
// compile's inputs (source path, flags, defines, compiler) lists every file the preprocessor
// read with its content hash, and the source_hash they gave. When every listed file still has
// that content, the source_hash is known without running the preprocessor (a touched include is
// a cache hit in milliseconds).
#pragma once
#include <cstdint>
#include <string>

#include "build_tools/blob_compiler.h"

namespace tileshade::build {

/// On a hit sets *source_hash and writes the depfile (naming depfile_target) from the manifest.
bool directLookup(const Toolchain& tc, const BlobCompileRequest& req, const std::string& cache_dir,
                  const std::string& depfile, const std::string& depfile_target, uint64_t* source_hash);

/// Records the files of a fresh preprocessing (read from its depfile) and their source_hash.
/// Best effort: a failure only costs the next build a preprocessing run.
void directStore(const Toolchain& tc, const BlobCompileRequest& req, const std::string& cache_dir,
                 const std::string& depfile, uint64_t source_hash);

}  // namespace tileshade::build
