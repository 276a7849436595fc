// overlay_runtime/catalog.cpp — loading and validating permutation blobs.
#include "overlay_runtime/catalog.h"

#include <algorithm>
#include <map>

#include "scene/atomic_file.h"

namespace tileshade {

void Catalog::refuse(const std::string& source, const std::string& kind, const std::string& detail) {
  refusals_.push_back({source, detail.empty() ? kind : kind + ": " + detail, kind});
}

bool Catalog::addBlob(const uint8_t* data, size_t size, const std::string& source) {
  return addBlobAs(data, size, source, nullptr, nullptr);
}

bool Catalog::addBlobAs(const uint8_t* data, size_t size, const std::string& source, const PermutationKey* want_key,
                        const KernelIsa* want_isa) {
  BlobInfo info;
  const uint8_t* code = nullptr;
  const BlobError e = parseBlob(data, size, kMaxBlobCodeSize, &info, &code);
  if (e != BlobError::None) {
    // A layout mismatch names the struct (the header's checksum held, so its size slots are readable).
    refuse(source, blobErrorText(e), e == BlobError::AbiLayoutMismatch ? abiSizeDifference(data) : std::string());
    return false;
  }
  if ((want_key && info.key != *want_key) || (want_isa && info.isa != *want_isa)) {
    refuse(source, "key or ISA differs from its name",
           "the header says " + blobStem(info.key, info.isa) + ", the catalog index lists it as " +
               blobStem(want_key ? *want_key : info.key, want_isa ? *want_isa : info.isa));
    return false;
  }
  if (!cpuSupports(info.isa)) {
    refuse(source, "ISA not supported by this CPU", isaName(info.isa));
    return false;
  }
  if (find(info.key, info.isa) >= 0) {
    refuse(source, "duplicate", "an already loaded blob is " + blobStem(info.key, info.isa));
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

std::string Catalog::refusalSummary(size_t examples) const {
  if (refusals_.empty()) return "";
  std::map<std::string, size_t> by_kind;
  for (const CatalogRefusal& r : refusals_) ++by_kind[r.kind];
  std::string s = "refused " + std::to_string(refusals_.size()) + " blob" + (refusals_.size() == 1 ? "" : "s") + " (";
  bool first = true;
  for (const auto& [kind, n] : by_kind) {
    s += (first ? "" : ", ") + std::to_string(n) + " " + kind;
    first = false;
  }
  s += "): ";
  for (size_t i = 0; i < refusals_.size() && i < examples; ++i)
    s += (i ? "; " : "") + refusals_[i].source + ": " + refusals_[i].reason;
  if (refusals_.size() > examples) s += "; ...";
  return s;
}

int Catalog::find(PermutationKey key, KernelIsa isa) const {
  for (size_t i = 0; i < entries_.size(); ++i)
    if (entries_[i].info.key == key && entries_[i].info.isa == isa) return int(i);
  return -1;
}

bool Catalog::chooseIsa(PermutationKey mode, KernelIsa* out) const {
  for (KernelIsa isa : kernelIsasByPreference())
    if (cpuSupports(isa) && find(uberKey(mode), isa) >= 0) {
      *out = isa;
      return true;
    }
  return false;
}

}  // namespace tileshade
