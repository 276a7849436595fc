// build_tools/build_one.h — one (key, ISA) through the content cache: the per-edge step of
// `tileshade build` (hidden subcommand `build-one`), also called directly by tests.
#pragma once
#include <string>
#include <vector>

#include "build_tools/blob_compiler.h"
#include "build_tools/build_record.h"

namespace tileshade::build {

struct BuildOneResult {
  BlobRecord record;          ///< on success
  BlobCompileResult compile;  ///< on failure: stage, verify failure, clang's diagnostics
  std::string error;          ///< on failure: one message naming the key
  bool up_to_date = false;    ///< keep_current: the outputs were already this blob; nothing written
  bool ok() const { return error.empty(); }
};

/// Computes the source hash (writing <out>/<stem>.d), then copies the blob from cache_dir
/// (empty: no cache) or compiles it, writes <stem>.bin/.h/.o and the record <stem>.json, and
/// stores a fresh blob in the cache. On failure removes every output of the stem.
BuildOneResult buildOne(const BlobCompileRequest& req, const std::string& cache_dir);

/// `build-one --key K --isa I --source S --include DIR --out DIR [--launcher CMD] [--cache DIR]`.
int runBuildOneCommand(const std::vector<std::string>& argv, const std::string& program);

}  // namespace tileshade::build
