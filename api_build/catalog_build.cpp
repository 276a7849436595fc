// api_build/catalog_build.cpp — tileshade::api::buildCatalog(): a key list through the permutation
// build's own steps (key selection, build-one through the content cache, catalog.json) into a
// validated public Catalog.
#include "tileshade/catalog_build.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <set>
#include <sstream>

#include "build_tools/catalog_writer.h"
#include "build_tools/key_selection.h"
#include "build_tools/local_build.h"
#include "permutations/blob_format.h"
#include "permutations/trusted_files.h"
#include "scene/worker_count.h"

namespace tileshade::api {

namespace fs = std::filesystem;

namespace {

bool selectKeys(const std::vector<std::string>& words, std::vector<PermutationKey>* out, std::string* error) {
  build::KeySelection sel;
  std::vector<PermutationKey> keys;
  for (const std::string& w : words)
    if (!build::parseKeyWord(w, &keys, error)) return *error = "key '" + w + "': " + *error, false;
  build::addKeys(&sel, keys);
  std::vector<PermutationKey> modes;
  if (!build::parseSpecModes("both", &modes, error)) return false;
  build::finishSelection(&sel, modes);
  *out = sel.keys;
  return true;
}

/// "best": the most preferred ISA this CPU runs; none given: every ISA of the table.
bool selectIsas(const std::vector<std::string>& names, std::vector<KernelIsa>* out, std::string* error) {
  auto add = [out](KernelIsa k) {
    if (std::find(out->begin(), out->end(), k) == out->end()) out->push_back(k);
  };
  for (const std::string& name : names) {
    KernelIsa isa;
    if (name == "best") {
      for (KernelIsa k : kernelIsasByPreference())
        if (cpuSupports(k)) {
          add(k);
          break;
        }
    } else if (parseIsa(name, &isa)) {
      add(isa);
    } else {
      *error = "unknown ISA '" + name + "' in CatalogBuildOptions::isas (best, " + isaNameList() + ")";
      return false;
    }
  }
  if (names.empty()) *out = kernelIsasByPreference();
  return true;
}

std::string absolute(const std::string& p) {
  std::error_code ec;
  const fs::path a = fs::absolute(p, ec);
  return ec ? p : a.lexically_normal().string();
}

/// The output and cache directories, created; the cache checked like `tileshade build` checks it.
bool prepareDirectories(const std::string& out, const std::string& cache, std::string* error) {
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) return *error = "cannot create output directory " + out + ": " + ec.message(), false;
  if (cache.empty()) return true;
  fs::create_directories(cache, ec);
  if (ec) return *error = "cannot create cache directory " + cache + ": " + ec.message(), false;
  return checkTrustedDirectory(cache, {"content cache", nullptr}, error);
}

/// Whether `stem` is "<keyId>.<isa>" as blobStem() writes it.
bool isBlobStem(const std::string& stem) {
  const size_t dot = stem.find('.');
  if (dot == std::string::npos) return false;
  std::string err;
  const std::optional<PermutationKey> key = parseKey(stem.substr(0, dot), &err);
  KernelIsa isa;
  return key && parseIsa(stem.substr(dot + 1), &isa) && blobStem(*key, isa) == stem;
}

/// Removes the outputs of blobs an earlier build left in `out_dir` whose stem is not in `keep`
/// (only files named <stem>.bin/.h/.o/.json/.d of a real blob stem); returns how many blobs.
size_t removeStaleBlobs(const std::string& out_dir, const std::set<std::string>& keep) {
  std::error_code ec;
  std::vector<std::string> stale;
  for (fs::directory_iterator it(out_dir, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path p = it->path();
    if (p.extension() != ".bin" || !it->is_regular_file(ec)) continue;
    const std::string stem = p.stem().string();
    if (!keep.count(stem) && isBlobStem(stem)) stale.push_back(stem);
  }
  for (const std::string& stem : stale)
    for (const char* ext : {".bin", ".h", ".o", ".json", ".d"}) fs::remove(out_dir + "/" + stem + ext, ec);
  return stale.size();
}

}  // namespace

bool buildCatalog(const std::vector<std::string>& keys, const CatalogBuildOptions& options, Catalog* out,
                  CatalogBuildReport* report, std::string* error) {
  const auto t0 = std::chrono::steady_clock::now();
  if (options.out_dir.empty()) return *error = "CatalogBuildOptions::out_dir is empty", false;
  if (options.jobs < 0 || options.jobs > 4096)
    return *error = "CatalogBuildOptions::jobs must be 0..4096 (got " + std::to_string(options.jobs) + ")", false;
  std::vector<PermutationKey> selected;
  std::vector<KernelIsa> isas;
  if (!selectKeys(keys, &selected, error) || !selectIsas(options.isas, &isas, error)) return false;
  const std::string root = absolute(options.shader_root.empty() ? std::string(TILESHADE_SOURCE_DIR) : options.shader_root);
  const std::string source = root + "/master_shader/master_shader.c";
  std::error_code ec;
  if (!fs::is_regular_file(source, ec))
    return *error = "master shader " + source + " does not exist (set CatalogBuildOptions::shader_root)", false;
  const std::string out_dir = absolute(options.out_dir);
  const std::string cache = options.use_cache ? absolute(options.cache_dir.empty() ? out_dir + "/.cache" : options.cache_dir) : "";
  if (!prepareDirectories(out_dir, cache, error)) return false;

  // The same runner as `tileshade build --compile-path inprocess`: biggest keys first, the first
  // compile of the process alone, outputs already of their blob kept, one progress line.
  std::vector<build::BlobCompileRequest> requests;
  std::vector<std::string> stems;
  for (PermutationKey k : selected)
    for (KernelIsa isa : isas) {
      build::BlobCompileRequest req;
      req.key = k;
      req.isa = isa;
      req.source = source;
      req.include_dir = root;
      req.out_dir = out_dir;
      req.cache_dir = cache;
      stems.push_back(req.stem());
      requests.push_back(std::move(req));
    }
  std::ostringstream quiet;
  const build::LocalBuildRun run =
      build::runLocalBuild(std::move(requests), cache, workerCount(options.jobs), false,
                           options.progress ? static_cast<std::ostream&>(std::cerr) : quiet);
  if (!run.failed.empty()) return *error = run.first_error, false;
  std::vector<build::BlobRecord> records;
  if (!build::readRecords(out_dir, stems, &records, error)) return false;
  if (records.size() != stems.size())
    return *error = out_dir + ": " + std::to_string(stems.size() - records.size()) + " blob record(s) missing after the build", false;
  const size_t stale = removeStaleBlobs(out_dir, std::set<std::string>(stems.begin(), stems.end()));
  if (!build::writeCatalog(out_dir, options.catalog_name, records, error)) return false;
  build::removeCatalogSignature(out_dir);  // a signature of an earlier build would not match
  Catalog built;
  if (!Catalog::fromDirectory(out_dir, DirectoryTrust{}, &built, error)) return false;
  if (report) {
    report->blobs = records.size();
    report->from_cache = size_t(std::count_if(records.begin(), records.end(), [](const auto& r) { return r.cached; }));
    report->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    report->stale_removed = stale;
  }
  *out = std::move(built);
  return true;
}

}  // namespace tileshade::api
