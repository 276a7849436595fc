// overlay_runtime/catalog.cpp — loading and validating permutation blobs.
#include "overlay_runtime/catalog.h"

#include <algorithm>
#include <filesystem>

#include "scene/atomic_file.h"

namespace tileshade {

uint32_t estimatedKernelCost(PermutationKey key) {
  // Weights: relative per-pixel work of the code a feature adds (measured order of magnitude:
  // specular > translucent/skin > other materials and light types > masks > sky).
  static const struct { Feature f; uint32_t w; } kWeights[] = {
      {Feature::SpecularAlbedo, 8}, {Feature::SpecularLights, 8}, {Feature::MatTranslucent, 4},
      {Feature::MatSkin, 4},        {Feature::MatFoliage, 2},     {Feature::MatMetallic, 2},
      {Feature::MatEmissive, 1},    {Feature::MatStandard, 1},    {Feature::LightSpot, 3},
      {Feature::LightLine, 3},      {Feature::LightPoint, 2},     {Feature::ClipPlanes, 2},
      {Feature::StencilMask, 1},    {Feature::DiffuseOnlyLights, 1}, {Feature::Sky, 1},
  };
  uint32_t c = 0;
  for (const auto& w : kWeights)
    if (key.has(w.f)) c += w.w;
  return c;
}

bool Catalog::addBlob(const uint8_t* data, size_t size, const std::string& source) {
  BlobInfo info;
  const uint8_t* code = nullptr;
  const BlobError e = parseBlob(data, size, kMaxBlobCodeSize, &info, &code);
  if (e != BlobError::None) {
    refusals_.push_back({source, blobErrorText(e)});
    return false;
  }
  if (!cpuSupports(info.isa)) {
    refusals_.push_back({source, std::string("ISA ") + isaName(info.isa) + " is not supported by this CPU"});
    return false;
  }
  if (find(info.key, info.isa) >= 0) {
    refusals_.push_back({source, "duplicate of an already loaded blob for " + blobStem(info.key, info.isa)});
    return false;
  }
  CatalogEntry entry;
  entry.info = info;
  entry.code.assign(code, code + info.code_size);
  entry.source = source;
  entry.cost = estimatedKernelCost(info.key);
  entries_.push_back(std::move(entry));
  return true;
}

bool Catalog::addDirectory(const std::string& dir, std::string* err) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    *err = dir + ": not a directory (expected the --out directory of `tileshade build`)";
    return false;
  }
  std::vector<fs::path> files;
  for (const auto& de : fs::directory_iterator(dir, ec)) {
    std::error_code fe;  // never throws: a symlink loop is kept, and refused by readFileBytes below
    if (de.path().extension() == ".bin" && (de.is_regular_file(fe) || de.is_symlink(fe))) files.push_back(de.path());
  }
  if (ec) {
    *err = dir + ": " + ec.message();
    return false;
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& p : files) {
    std::string bytes, read_err;
    if (!readFileBytes(p.string(), size_t(kBlobHeaderSize) + kMaxBlobCodeSize + 1, &bytes, &read_err)) {
      refusals_.push_back({p.string(), read_err});
      continue;
    }
    addBlob(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), p.string());
  }
  return true;
}

int Catalog::find(PermutationKey key, KernelIsa isa) const {
  for (size_t i = 0; i < entries_.size(); ++i)
    if (entries_[i].info.key == key && entries_[i].info.isa == isa) return int(i);
  return -1;
}

bool Catalog::chooseIsa(PermutationKey mode, KernelIsa* out) const {
  for (KernelIsa isa : {KernelIsa::Avx512, KernelIsa::Avx2})
    if (cpuSupports(isa) && find(uberKey(mode), isa) >= 0) {
      *out = isa;
      return true;
    }
  return false;
}

}  // namespace tileshade
