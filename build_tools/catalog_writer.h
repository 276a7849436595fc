// build_tools/catalog_writer.h — <out>/catalog.json, the index of every blob a build produced (key,
// ISA, file, BLAKE2b-256 digest; feature table hash and kernel ABI), and its signature catalog.sig.
#pragma once
#include <string>
#include <vector>

#include "build_tools/build_record.h"

namespace tileshade::build {

/// The catalog text for these records (sorted by key, then ISA).
std::string catalogJson(const std::string& name, std::vector<BlobRecord> records);
/// Writes <out_dir>/catalog.json atomically, after checking that every .bin on disk still has the
/// digest its record says (nothing changed them between build-one and the catalog step).
bool writeCatalog(const std::string& out_dir, const std::string& name, const std::vector<BlobRecord>& records,
                  std::string* err);

/// Reads the records <out_dir>/<stem>.json of the given stems; missing ones are skipped
/// (failed keys have none), malformed ones fail.
bool readRecords(const std::string& out_dir, const std::vector<std::string>& stems, std::vector<BlobRecord>* out,
                 std::string* err);

/// Signs <out_dir>/catalog.json with the Ed25519 secret key in key_file (which must be private to
/// this user), after checking every listed blob against its digest: writes <out_dir>/catalog.sig.
bool signCatalog(const std::string& out_dir, const std::string& key_file, std::string* err);
/// Removes a catalog.sig left by an earlier signed build (it would not match the new index).
void removeCatalogSignature(const std::string& out_dir);

/// `build-catalog --out DIR --name NAME --records FILE` (FILE: one record path per line).
int runBuildCatalogCommand(const std::vector<std::string>& argv, const std::string& program);

}  // namespace tileshade::build
