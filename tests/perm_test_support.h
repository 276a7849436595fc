// tests/perm_test_support.h — building small permutation catalogs for the perm tests (through the
// content cache under the build tree, so re-runs compile nothing) and rendering with them.
#pragma once
#include <algorithm>
#include <atomic>
#include <filesystem>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>

#include "build_tools/build_one.h"
#include "build_tools/catalog_writer.h"
#include "overlay_runtime/catalog.h"
#include "overlay_runtime/frame_renderer.h"
#include "tests/support/test_paths.h"

namespace tileshade::test {

/// Builds `keys` plus both übershaders for `isa` into scratch dir `name`, with its catalog.json
/// index, as `tileshade build` does; returns the directory.
inline std::string buildCatalogDir(const std::string& name, std::vector<PermutationKey> keys, KernelIsa isa) {
  keys.push_back(uberKey(PermutationKey{}));
  PermutationKey sg;
  sg.set(Feature::SpecSg);
  keys.push_back(uberKey(sg));
  for (PermutationKey& k : keys) k = canonicalize(k);
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  const std::string out = scratchDir(name);
  // The content cache the executable's embedded blobs were built through (build_tools/cmake):
  // keys they share compile nothing here.
  const std::string cache = std::string(TILESHADE_BINARY_DIR) + "/embedded_blobs/.cache";
  std::filesystem::create_directories(cache);
  std::atomic<size_t> next{0};
  std::mutex m;
  std::vector<std::string> errors;
  std::vector<build::BlobRecord> records;
  auto work = [&] {
    for (size_t i = next++; i < keys.size(); i = next++) {
      build::BlobCompileRequest req;
      req.key = keys[i];
      req.isa = isa;
      req.source = std::string(TILESHADE_SOURCE_DIR) + "/master_shader/master_shader.c";
      req.include_dir = TILESHADE_SOURCE_DIR;
      req.out_dir = out;
      const build::BuildOneResult r = build::buildOne(req, cache);
      std::lock_guard<std::mutex> lock(m);
      if (!r.ok()) errors.push_back(r.error + "\n" + r.compile.diagnostics);
      else records.push_back(r.record);
    }
  };
  std::thread t(work);
  work();
  t.join();
  for (const std::string& e : errors) FAIL(e);
  std::string err;
  if (!build::writeCatalog(out, name, records, &err)) FAIL(err);
  return out;
}

inline std::shared_ptr<Catalog> loadCatalog(const std::string& dir, std::shared_ptr<Catalog> c = nullptr) {
  if (!c) c = std::make_shared<Catalog>();
  std::string err;
  REQUIRE(c->addDirectory(dir, &err));
  return c;
}

/// The `n` most frequent keys the classifier produces for a scene (uber mode).
inline std::vector<PermutationKey> topKeys(const GBuffer& g, const LightList& l, size_t n, bool sg = false) {
  RenderOptions o;
  o.specular_sg = sg;
  std::string err;
  auto r = FrameRenderer::create(o, &err);
  REQUIRE(r);
  HdrImage img;
  FrameStats fs;
  REQUIRE(r->render(g, l, &img, &fs, &err));
  std::vector<std::pair<uint64_t, uint32_t>> counted;
  for (const auto& [k, c] : fs.subtiles_per_key) counted.push_back({c, k});
  std::sort(counted.rbegin(), counted.rend());
  std::vector<PermutationKey> keys;
  for (size_t i = 0; i < counted.size() && i < n; ++i) keys.push_back(PermutationKey{counted[i].second});
  return keys;
}

inline HdrImage renderWith(const GBuffer& g, const LightList& l, RenderOptions o, FrameStats* fs = nullptr) {
  std::string err;
  auto r = FrameRenderer::create(o, &err);
  INFO(err);
  REQUIRE(r);
  HdrImage img;
  FrameStats local;
  REQUIRE(r->render(g, l, &img, fs ? fs : &local, &err));
  return img;
}

inline size_t differingWords(const HdrImage& a, const HdrImage& b) {
  REQUIRE(a.rgba.size() == b.rgba.size());
  size_t n = 0;
  for (size_t i = 0; i < a.rgba.size(); ++i) n += a.rgba[i] != b.rgba[i];
  return n;
}

}  // namespace tileshade::test
