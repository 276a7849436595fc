// permutations/catalog_index.cpp — strict reading of catalog.json (nlohmann::json, no exceptions out).
#include "permutations/catalog_index.h"

#include <cstdio>
#include <set>

#include <nlohmann/json.hpp>

#include "master_shader/kernel_abi.h"
#include "permutations/blob_format.h"

namespace tileshade {

std::string catalogBlobFile(PermutationKey key, KernelIsa isa) { return blobStem(key, isa) + ".bin"; }

namespace {

std::string hex64(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

/// One entry; *why says what is wrong with it.
bool parseEntry(const nlohmann::json& b, CatalogIndexEntry* e, std::string* why) {
  if (!b.is_object()) return *why = "not an object", false;
  const auto bits = b.find("bits");
  if (bits == b.end() || !bits->is_number_unsigned() || bits->get<uint64_t>() > 0xFFFFFFFFull)
    return *why = "missing or invalid \"bits\"", false;
  e->key = PermutationKey{bits->get<uint32_t>()};
  if (!isCanonical(e->key)) return *why = "key bits " + std::to_string(e->key.bits) + " are not a canonical key", false;
  const auto isa = b.find("isa");
  if (isa == b.end() || !isa->is_string() || !parseIsa(isa->get<std::string>(), &e->isa))
    return *why = "missing or unknown \"isa\"", false;
  const auto files = b.find("files");
  if (files == b.end() || !files->is_object() || !files->contains("bin") || !(*files)["bin"].is_string())
    return *why = "missing \"files\".\"bin\"", false;
  e->file = (*files)["bin"].get<std::string>();
  if (e->file != catalogBlobFile(e->key, e->isa))
    return *why = "file \"" + e->file + "\" is not the name of key " + keyToId(e->key) + " for " + isaName(e->isa) +
                  " (expected " + catalogBlobFile(e->key, e->isa) + ")",
           false;
  const auto digest = b.find("blake2b");
  if (digest == b.end() || !digest->is_string() || !fromHex(digest->get<std::string>(), e->digest.data(), 32))
    return *why = "missing or malformed \"blake2b\" digest (64 hex digits)", false;
  const auto size = b.find("blob_size");
  if (size == b.end() || !size->is_number_unsigned() ||
      size->get<uint64_t>() > uint64_t(kBlobHeaderSize) + kMaxBlobCodeSize || size->get<uint64_t>() <= kBlobHeaderSize)
    return *why = "missing or out-of-range \"blob_size\"", false;
  e->blob_size = size->get<uint32_t>();
  return true;
}

}  // namespace

bool parseCatalogIndex(const std::string& text, const std::string& path, CatalogIndex* out, std::string* err) {
  if (text.size() > kMaxCatalogIndexBytes) return *err = path + ": larger than the catalog index limit", false;
  nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return *err = path + ": not valid JSON (a catalog.json object)", false;
  auto str = [&](const char* k) { return j.contains(k) && j[k].is_string() ? j[k].get<std::string>() : std::string(); };
  auto num = [&](const char* k) -> long long {
    return j.contains(k) && j[k].is_number_integer() ? j[k].get<long long>() : -1;
  };
  if (str("format") != "tileshade-catalog") return *err = path + ": not a tileshade catalog (\"format\")", false;
  if (num("version") != kCatalogIndexVersion)
    return *err = path + ": catalog index version " + std::to_string(num("version")) + ", this tileshade reads " +
                  std::to_string(kCatalogIndexVersion) + " (rebuild the catalog)",
           false;
  if (str("feature_table_hash") != hex64(featureTableHash()))
    return *err = path + ": built with another features.def (feature table hash " + str("feature_table_hash") +
                  ", this executable's is " + hex64(featureTableHash()) + ")",
           false;
  if (num("abi_version") != TS_KERNEL_ABI_VERSION || num("abi_layout") != (long long)kernelAbiLayout() ||
      num("blob_format_version") != kBlobFormatVersion)
    return *err = path + ": built for another kernel ABI or blob format (rebuild the catalog)", false;
  out->name = str("name");
  if (!j.contains("blobs") || !j["blobs"].is_array()) return *err = path + ": no \"blobs\" array", false;
  if (j["blobs"].size() > kMaxCatalogBlobs)
    return *err = path + ": more than " + std::to_string(kMaxCatalogBlobs) + " blobs", false;
  std::set<std::string> seen;
  size_t i = 0;
  for (const nlohmann::json& b : j["blobs"]) {
    CatalogIndexEntry e;
    std::string why;
    if (!parseEntry(b, &e, &why)) return *err = path + ": blob " + std::to_string(i) + ": " + why, false;
    if (!seen.insert(e.file).second) return *err = path + ": blob " + std::to_string(i) + ": " + e.file + " listed twice", false;
    out->blobs.push_back(std::move(e));
    ++i;
  }
  return true;
}

}  // namespace tileshade
