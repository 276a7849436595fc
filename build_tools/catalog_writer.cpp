// build_tools/catalog_writer.cpp — catalog.json from the per-blob records.
#include "build_tools/catalog_writer.h"

#include <algorithm>
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>

#include "command_line/arguments.h"
#include "master_shader/kernel_abi.h"
#include "permutations/blob_format.h"
#include "permutations/catalog_crypto.h"
#include "permutations/catalog_index.h"
#include "permutations/trusted_files.h"
#include "scene/atomic_file.h"

namespace tileshade::build {

std::string catalogJson(const std::string& name, std::vector<BlobRecord> records) {
  std::sort(records.begin(), records.end(), [](const BlobRecord& a, const BlobRecord& b) {
    return a.key.bits != b.key.bits ? a.key.bits < b.key.bits : a.isa < b.isa;
  });
  nlohmann::ordered_json j;
  j["format"] = "tileshade-catalog";
  j["version"] = kCatalogIndexVersion;
  j["name"] = name;
  j["feature_table_hash"] = hex16(featureTableHash());
  j["abi_version"] = TS_KERNEL_ABI_VERSION;
  j["abi_layout"] = kernelAbiLayout();
  j["blob_format_version"] = kBlobFormatVersion;
  nlohmann::ordered_json blobs = nlohmann::ordered_json::array();
  for (const BlobRecord& r : records) blobs.push_back(recordJson(r));
  j["blobs"] = blobs;
  return j.dump(2) + "\n";
}

bool writeCatalog(const std::string& out_dir, const std::string& name, const std::vector<BlobRecord>& records,
                  std::string* err) {
  for (const BlobRecord& r : records) {
    std::string bytes;
    if (!readFileBytes(out_dir + "/" + r.stem + ".bin", size_t(kBlobHeaderSize) + kMaxBlobCodeSize, &bytes, err))
      return false;
    if (toHex(blobDigest(bytes.data(), bytes.size())) != r.digest) {
      *err = out_dir + "/" + r.stem + ".bin: changed after it was built (its digest is not its record's)";
      return false;
    }
  }
  return writeBytesAtomically(out_dir + "/catalog.json", catalogJson(name, records), err);
}

bool signCatalog(const std::string& out_dir, const std::string& key_file, std::string* err) {
  std::string key_text, index_text;
  SecretKey sk;
  if (!readTrustedFile(key_file, 4096, true, true, {"secret key", nullptr}, &key_text, err)) return false;
  if (!parseSecretKey(key_text, &sk, err)) return *err = key_file + ": " + *err, false;
  if (!readFileBytes(out_dir + "/catalog.json", kMaxCatalogIndexBytes, &index_text, err)) return false;
  CatalogIndex index;
  if (!parseCatalogIndex(index_text, out_dir + "/catalog.json", &index, err)) return false;
  for (const CatalogIndexEntry& b : index.blobs) {
    std::string bytes;
    if (!readFileBytes(out_dir + "/" + b.file, size_t(kBlobHeaderSize) + kMaxBlobCodeSize, &bytes, err)) return false;
    if (!digestsEqual(blobDigest(bytes.data(), bytes.size()), b.digest))
      return *err = out_dir + "/" + b.file + ": does not match its digest in catalog.json: not signed", false;
  }
  const Signature sig = signCatalogIndex(sk, index_text);
  const bool ok = writeBytesAtomically(out_dir + "/catalog.sig", formatSignature(publicKeyOf(sk), sig), err);
  sk.fill(0);
  return ok;
}

void removeCatalogSignature(const std::string& out_dir) {
  std::error_code ec;
  std::filesystem::remove(out_dir + "/catalog.sig", ec);
}

bool readRecords(const std::string& out_dir, const std::vector<std::string>& stems, std::vector<BlobRecord>* out,
                 std::string* err) {
  for (const std::string& stem : stems) {
    const std::string path = out_dir + "/" + stem + ".json";
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) continue;
    BlobRecord r;
    if (!readRecord(path, &r, err)) return false;
    out->push_back(r);
  }
  return true;
}

int runBuildCatalogCommand(const std::vector<std::string>& argv, const std::string& program) {
  const command_line::CommandSpec cmd{"build-catalog",
                       program + " build-catalog --out DIR --records FILE [--name NAME]",
                       "Writes DIR/catalog.json from the blob records listed in FILE (the final step of a\n"
                       "`build`, run by ninja).",
                       {{"out", "DIR", "build directory"},
                        {"records", "FILE", "file listing one <stem>.json record per line"},
                        {"name", "NAME", "catalog name"}},
                       0, 0, program};
  command_line::Arguments args;
  std::string err;
  auto fail = [&](const std::string& m) {
    std::cerr << program << " build-catalog: " << m << "\n";
    return 1;
  };
  if (int rc = command_line::handleParse(cmd, args, argv); rc >= 0) return rc;
  if (!args.has("out") || !args.has("records")) return fail("--out and --records are required");
  const std::string out = args.get("out");
  std::string list;
  if (!readFileBytes(args.get("records"), 1u << 28, &list, &err)) return fail(err);
  std::vector<BlobRecord> records;
  size_t start = 0;
  while (start < list.size()) {
    size_t end = list.find_first_of("\n ", start);
    if (end == std::string::npos) end = list.size();
    const std::string path = list.substr(start, end - start);
    start = end + 1;
    if (path.empty()) continue;
    BlobRecord r;
    const std::string full = path[0] == '/' ? path : out + "/" + path;
    if (!readRecord(full, &r, &err)) return fail(err);
    records.push_back(r);
  }
  if (!writeCatalog(out, args.get("name", "permutations"), records, &err)) return fail(err);
  return 0;
}

}  // namespace tileshade::build
