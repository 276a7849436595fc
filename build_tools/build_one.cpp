// build_tools/build_one.cpp — build-one: hash, cache fetch or compile, outputs, record.
#include "build_tools/build_one.h"

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <iostream>

#include "build_tools/blob_cache.h"
#include "build_tools/direct_hash.h"
#include "build_tools/process.h"
#include "command_line/arguments.h"
#include "permutations/catalog_crypto.h"
#include "permutations/trusted_files.h"

namespace tileshade::build {

namespace fs = std::filesystem;

namespace {

void removeOutputs(const std::string& out_dir, const std::string& stem) {
  std::error_code ec;
  for (const char* ext : {".bin", ".h", ".o", ".json", ".d"}) fs::remove(out_dir + "/" + stem + ext, ec);
}

BlobRecord recordOf(const BlobInfo& info, const std::string& stem, size_t blob_size) {
  BlobRecord r;
  r.key = info.key;
  r.isa = info.isa;
  r.stem = stem;
  r.code_size = info.code_size;
  r.blob_size = uint32_t(blob_size);
  r.entry_offset = info.entry_offset;
  r.source_hash = info.source_hash;
  r.code_checksum = info.code_checksum;
  return r;
}

}  // namespace

BuildOneResult buildOne(const BlobCompileRequest& req, const std::string& cache_dir) {
  const auto t0 = std::chrono::steady_clock::now();
  BuildOneResult res;
  const std::string stem = req.stem();
  auto failWith = [&](const std::string& msg) {
    res.error = msg;
    removeOutputs(req.out_dir, stem);
    return res;
  };
  Toolchain tc;
  std::string err;
  if (!findToolchain(&tc, &err)) return failWith(err);
  std::error_code ec;
  fs::create_directories(req.out_dir, ec);
  if (ec) return failWith("cannot create output directory " + req.out_dir + ": " + ec.message());
  uint64_t hash = 0;
  const std::string depfile = req.out_dir + "/" + stem + ".d";
  if (!directLookup(tc, req, cache_dir, depfile, stem + ".bin", &hash)) {
    if (!computeSourceHash(tc, req, depfile, stem + ".bin", &hash, &res.compile)) return failWith(res.compile.error);
    directStore(tc, req, cache_dir, depfile, hash);
  }
  const uint64_t max_size = req.max_image_size ? req.max_image_size : defaultOverlayBytes();
  BlobRecord rec;
  std::string bin, warning;
  const uint64_t address = cacheAddress(hash, req.launcher);
  if (cacheFetch(cache_dir, address, hash, stem, uint32_t(max_size), req.out_dir, !req.trust_cache, &rec, &bin, &warning)) {
    rec.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rec.digest = toHex(blobDigest(bin.data(), bin.size()));
  } else {
    if (!warning.empty()) std::cerr << "warning: " << warning << "\n";
    res.compile = compileBlob(tc, req, hash);
    if (!res.compile.ok()) return failWith(res.compile.error);
    if (!writeBlobOutputs(req.out_dir, stem, res.compile.blob, res.compile.info, &err)) return failWith(err);
    rec = recordOf(res.compile.info, stem, res.compile.blob.size());
    rec.digest = toHex(blobDigest(res.compile.blob.data(), res.compile.blob.size()));
    rec.compile_seconds = res.compile.seconds;
    rec.cached = false;
    rec.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::string cache_err;
    if (!cacheStore(cache_dir, address, stem, req.out_dir, rec, &cache_err))
      std::cerr << "warning: blob not cached: " << cache_err << "\n";
  }
  if (!writeRecord(req.out_dir + "/" + stem + ".json", rec, &err)) return failWith(err);
  res.record = rec;
  return res;
}

int runBuildOneCommand(const std::vector<std::string>& argv, const std::string& program) {
  const command_line::CommandSpec cmd{
      "build-one",
      program + " build-one --key K --isa ISA --source S --include DIR --out DIR [options]",
      "Builds ONE permutation blob (the step `build` runs per key and ISA through ninja): hashes\n"
      "the preprocessed source, takes the blob from the content cache or compiles, links and\n"
      "verifies it, and writes <stem>.bin/.h/.o/.json/.d into --out.",
      {{"key", "K", "canonical key: feature names (A|B), a number or an id (k0241)"},
       {"isa", "ISA", "one of " + isaNameList()},
       {"source", "S", "the master shader source (master_shader/master_shader.c)"},
       {"include", "DIR", "include directory (the project root)"},
       {"out", "DIR", "output directory"},
       {"launcher", "CMD", "compiler launcher prefixed to the compile (ccache, distcc)"},
       {"cache", "DIR", "content cache directory (default: none)"},
       {"trust-cache", "", "accept a cache directory or entries that others can write"},
       {"max-size", "BYTES", "largest image accepted (default: the default overlay area)"}},
      0, 0, program};
  command_line::Arguments args;
  std::string err;
  auto fail = [&](const std::string& m) {
    std::cerr << program << " build-one: " << m << "\n";
    return 1;
  };
  if (int rc = command_line::handleParse(cmd, args, argv); rc >= 0) return rc;
  for (const char* required : {"key", "isa", "source", "include", "out"})
    if (!args.has(required)) return fail(std::string("--") + required + " is required");
  BlobCompileRequest req;
  const auto key = parseKey(args.get("key"), &err);
  if (!key) return fail(err);
  if (!isCanonical(*key))
    return fail("key " + keyToNames(*key) + " is not canonical (its canonical form is " +
                keyToNames(canonicalize(*key)) + ")");
  req.key = *key;
  if (!parseIsa(args.get("isa"), &req.isa)) return fail("unknown ISA '" + args.get("isa") + "' (" + isaNameList() + ")");
  req.source = args.get("source");
  req.include_dir = args.get("include");
  req.out_dir = args.get("out");
  req.launcher = splitWords(args.get("launcher"));
  const std::string cache = args.get("cache");
  req.cache_dir = cache;
  req.trust_cache = args.has("trust-cache");
  long long max_size = 0;
  if (!args.getInt("max-size", 1, 1LL << 32, 0, &max_size, &err)) return fail(err);
  req.max_image_size = uint64_t(max_size);
  std::error_code ec;
  if (!fs::is_regular_file(req.source, ec)) return fail("source file " + req.source + " does not exist");
  if (!fs::is_directory(req.include_dir, ec)) return fail("include directory " + req.include_dir + " does not exist");
  fs::create_directories(req.out_dir, ec);
  if (ec || access(req.out_dir.c_str(), W_OK) != 0) return fail("cannot write to output directory " + req.out_dir);
  if (!cache.empty()) {
    fs::create_directories(cache, ec);
    if (ec) return fail("cannot create cache directory " + cache + ": " + ec.message());
    if (!req.trust_cache && !checkTrustedDirectory(cache, {"content cache", "--trust-cache"}, &err)) return fail(err);
  }
  const BuildOneResult r = buildOne(req, cache);
  if (!r.ok()) {
    std::cerr << program << " build-one: " << r.error << "\n";
    if (!r.compile.diagnostics.empty()) std::cerr << r.compile.diagnostics;
    return 1;
  }
  return 0;
}

}  // namespace tileshade::build
