// build_tools/catalog_writer.h — <out>/catalog.json: every blob a build produced, with the feature
// table hash and kernel ABI it was built against (the runtime reads the .bin files themselves).
#pragma once
#include <string>
#include <vector>

#include "build_tools/build_record.h"

namespace tileshade::build {

/// The catalog text for these records (sorted by key, then ISA).
std::string catalogJson(const std::string& name, std::vector<BlobRecord> records);
/// Writes <out_dir>/catalog.json atomically.
bool writeCatalog(const std::string& out_dir, const std::string& name, const std::vector<BlobRecord>& records,
                  std::string* err);

/// Reads the records <out_dir>/<stem>.json of the given stems; missing ones are skipped
/// (failed keys have none), malformed ones fail.
bool readRecords(const std::string& out_dir, const std::vector<std::string>& stems, std::vector<BlobRecord>* out,
                 std::string* err);

/// `build-catalog --out DIR --name NAME --records FILE` (FILE: one record path per line).
int runBuildCatalogCommand(const std::vector<std::string>& argv, const std::string& program);

}  // namespace tileshade::build
