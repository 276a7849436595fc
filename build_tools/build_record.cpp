// build_tools/build_record.cpp — the per-blob JSON record (nlohmann::json).
#include "build_tools/build_record.h"

#include <cstdio>

#include <nlohmann/json.hpp>

#include "scene/atomic_file.h"

namespace tileshade::build {

std::string hex16(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

nlohmann::ordered_json recordJson(const BlobRecord& r) {
  nlohmann::ordered_json j;
  j["key"] = keyToId(r.key);
  j["bits"] = r.key.bits;
  j["features"] = keyToNames(r.key);
  j["isa"] = isaName(r.isa);
  j["stem"] = r.stem;
  j["files"] = {{"bin", r.stem + ".bin"}, {"h", r.stem + ".h"}, {"o", r.stem + ".o"}};
  j["code_size"] = r.code_size;
  j["blob_size"] = r.blob_size;
  j["entry_offset"] = r.entry_offset;
  j["source_hash"] = hex16(r.source_hash);
  j["code_checksum"] = hex16(r.code_checksum);
  j["blake2b"] = r.digest;
  j["compile_seconds"] = r.compile_seconds;
  j["seconds"] = r.seconds;
  j["cached"] = r.cached;
  j["cache_address"] = hex16(r.cache_address);
  return j;
}

std::string recordToJson(const BlobRecord& r) { return recordJson(r).dump(2) + "\n"; }

bool readRecord(const std::string& path, BlobRecord* out, std::string* err) {
  std::string text;
  if (!readFileBytes(path, 1 << 20, &text, err)) return false;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    out->key = PermutationKey{j.at("bits").get<uint32_t>()};
    if (!parseIsa(j.at("isa").get<std::string>(), &out->isa)) throw std::runtime_error("unknown isa");
    out->stem = j.at("stem").get<std::string>();
    out->code_size = j.at("code_size").get<uint32_t>();
    out->blob_size = j.at("blob_size").get<uint32_t>();
    out->entry_offset = j.at("entry_offset").get<uint32_t>();
    out->source_hash = std::stoull(j.at("source_hash").get<std::string>(), nullptr, 16);
    out->code_checksum = std::stoull(j.at("code_checksum").get<std::string>(), nullptr, 16);
    out->digest = j.at("blake2b").get<std::string>();
    if (out->digest.size() != 64) throw std::runtime_error("blake2b is not 64 hex digits");
    out->compile_seconds = j.at("compile_seconds").get<double>();
    out->seconds = j.at("seconds").get<double>();
    out->cached = j.at("cached").get<bool>();
    out->cache_address = std::stoull(j.value("cache_address", std::string("0")), nullptr, 16);
  } catch (const std::exception& e) {
    *err = path + ": not a blob record (" + e.what() + ")";
    return false;
  }
  return true;
}

bool writeRecord(const std::string& path, const BlobRecord& r, std::string* err) {
  return writeBytesAtomically(path, recordToJson(r), err);
}

}  // namespace tileshade::build
