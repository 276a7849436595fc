// build_tools/catalog_writer.cpp — catalog.json from the per-blob records.
#include "build_tools/catalog_writer.h"

#include <algorithm>
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>

#include "build_tools/build_args.h"
#include "master_shader/kernel_abi.h"
#include "permutations/blob_format.h"
#include "scene/atomic_file.h"

namespace tileshade::build {

std::string catalogJson(const std::string& name, std::vector<BlobRecord> records) {
  std::sort(records.begin(), records.end(), [](const BlobRecord& a, const BlobRecord& b) {
    return a.key.bits != b.key.bits ? a.key.bits < b.key.bits : a.isa < b.isa;
  });
  nlohmann::ordered_json j;
  j["format"] = "tileshade-catalog";
  j["version"] = 1;
  j["name"] = name;
  j["feature_table_hash"] = hex16(featureTableHash());
  j["abi_version"] = TS_KERNEL_ABI_VERSION;
  j["abi_layout"] = TS_KERNEL_ABI_LAYOUT;
  j["blob_format_version"] = kBlobFormatVersion;
  nlohmann::ordered_json blobs = nlohmann::ordered_json::array();
  for (const BlobRecord& r : records) blobs.push_back(recordJson(r));
  j["blobs"] = blobs;
  return j.dump(2) + "\n";
}

bool writeCatalog(const std::string& out_dir, const std::string& name, const std::vector<BlobRecord>& records,
                  std::string* err) {
  return writeBytesAtomically(out_dir + "/catalog.json", catalogJson(name, records), err);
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
  const ArgCommand cmd{"build-catalog",
                       program + " build-catalog --out DIR --records FILE [--name NAME]",
                       "Writes DIR/catalog.json from the blob records listed in FILE (the final step of a\n"
                       "`build`, run by ninja).",
                       {{"out", "DIR", "build directory"},
                        {"records", "FILE", "file listing one <stem>.json record per line"},
                        {"name", "NAME", "catalog name"}},
                       false};
  ParsedArgs args;
  std::string err;
  auto fail = [&](const std::string& m) {
    std::cerr << program << " build-catalog: " << m << "\n";
    return 1;
  };
  if (!parseArgs(cmd, argv, &args, &err)) return fail(err);
  if (args.help) {
    std::cout << argHelp(cmd);
    return 0;
  }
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
