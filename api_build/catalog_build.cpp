// api_build/catalog_build.cpp — tileshade::api::buildCatalog(): a key list through the permutation
// build's own steps (key selection, build-one through the content cache, catalog.json) into a
// validated public Catalog.
#include "tileshade/catalog_build.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <thread>

#include "build_tools/build_one.h"
#include "build_tools/catalog_writer.h"
#include "build_tools/key_selection.h"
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

  struct Job {
    PermutationKey key;
    KernelIsa isa;
  };
  std::vector<Job> jobs;
  for (PermutationKey k : selected)
    for (KernelIsa isa : isas) jobs.push_back({k, isa});
  std::atomic<size_t> next{0};
  std::mutex mutex;
  std::vector<build::BlobRecord> records;
  std::string first_error;
  auto work = [&] {
    for (size_t i = next++; i < jobs.size(); i = next++) {
      build::BlobCompileRequest req;
      req.key = jobs[i].key;
      req.isa = jobs[i].isa;
      req.source = source;
      req.include_dir = root;
      req.out_dir = out_dir;
      req.cache_dir = cache;
      const build::BuildOneResult r = build::buildOne(req, cache);
      std::lock_guard<std::mutex> lock(mutex);
      if (r.ok()) records.push_back(r.record);
      else if (first_error.empty())
        first_error = r.error + (r.compile.diagnostics.empty() ? "" : "\n" + r.compile.diagnostics.substr(0, 2000));
    }
  };
  const size_t threads = std::min<size_t>(jobs.size(), size_t(workerCount(options.jobs)));
  std::vector<std::thread> pool;
  for (size_t t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (!first_error.empty()) return *error = first_error, false;
  if (!build::writeCatalog(out_dir, options.catalog_name, records, error)) return false;
  build::removeCatalogSignature(out_dir);  // a signature of an earlier build would not match
  Catalog built;
  if (!Catalog::fromDirectory(out_dir, DirectoryTrust{}, &built, error)) return false;
  if (report) {
    report->blobs = records.size();
    report->from_cache = size_t(std::count_if(records.begin(), records.end(), [](const auto& r) { return r.cached; }));
    report->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  *out = std::move(built);
  return true;
}

}  // namespace tileshade::api
