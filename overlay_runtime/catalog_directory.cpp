// overlay_runtime/catalog_directory.cpp — loading a catalog directory through the trust model:
// trusted owner and mode, catalog.json (optionally signed), then each listed blob by its digest.
#include <dirent.h>

#include <algorithm>
#include <set>

#include "overlay_runtime/catalog.h"
#include "permutations/catalog_index.h"
#include "permutations/trusted_files.h"

namespace tileshade {

namespace {

constexpr TrustSubject kCatalogSubject{"catalog directory", "--trust-catalog"};

/// The *.bin names in a directory (no recursion, symlinks listed by name only: they are then
/// refused by the O_NOFOLLOW open). Never throws.
bool listBlobFiles(const std::string& dir, std::vector<std::string>* out, std::string* err) {
  DIR* d = opendir(dir.c_str());
  if (!d) return *err = dir + ": cannot list the directory", false;
  while (const dirent* e = readdir(d)) {
    const std::string name = e->d_name;
    if (name.size() > 4 && name.ends_with(".bin")) out->push_back(name);
  }
  closedir(d);
  std::sort(out->begin(), out->end());
  return true;
}

/// catalog.sig against the required signer.
bool checkSignature(const std::string& real, const std::string& dir, const std::string& index_bytes,
                    const CatalogTrust& trust, std::string* err) {
  std::string text, e;
  if (!readTrustedFile(real + "/catalog.sig", 4096, !trust.trust_permissions, false, kCatalogSubject, &text, &e)) {
    *err = dir + ": the catalog is not signed (" + e + "), and --require-signature was given";
    return false;
  }
  PublicKey signer{};
  Signature sig{};
  if (!parseSignature(text, &signer, &sig, &e)) return *err = dir + "/catalog.sig: " + e, false;
  if (signer != trust.signer) {
    *err = dir + ": catalog signed by key " + keyId(signer) + ", not by the required key " + keyId(trust.signer);
    return false;
  }
  if (!verifyCatalogIndex(trust.signer, index_bytes, sig)) {
    *err = dir + ": the signature of catalog.json does not verify (the index was changed after it was signed)";
    return false;
  }
  return true;
}

}  // namespace

bool Catalog::addDirectory(const std::string& dir, std::string* err, const CatalogTrust& trust) {
  std::string real = dir;
  if (!trust.trust_permissions) {
    if (!checkTrustedDirectory(dir, kCatalogSubject, err, &real)) return false;
  }
  std::string index_bytes, e;
  if (!readTrustedFile(real + "/catalog.json", kMaxCatalogIndexBytes, !trust.trust_permissions, false, kCatalogSubject,
                       &index_bytes, &e)) {
    *err = dir + ": no readable catalog.json (" + e +
           "); a catalog directory is the --out of `tileshade build`, whose index lists every blob's digest";
    return false;
  }
  if (!cryptoReady()) return *err = "libsodium could not be initialised", false;
  if (trust.require_signature && !checkSignature(real, dir, index_bytes, trust, err)) return false;
  CatalogIndex index;
  if (!parseCatalogIndex(index_bytes, dir + "/catalog.json", &index, err)) return false;

  Catalog staged;  // nothing is added to *this unless the whole directory may be used
  std::set<std::string> listed;
  for (const CatalogIndexEntry& b : index.blobs) {
    listed.insert(b.file);
    const std::string path = dir + "/" + b.file;
    std::string bytes;
    if (!readTrustedFile(real + "/" + b.file, size_t(kBlobHeaderSize) + kMaxBlobCodeSize, !trust.trust_permissions,
                         false, kCatalogSubject, &bytes, &e)) {
      staged.refuse(path, "unreadable or untrusted file", e);
      continue;
    }
    const Digest d = blobDigest(bytes.data(), bytes.size());
    if (!digestsEqual(d, b.digest)) {
      staged.refuse(path, "digest mismatch",
                    "BLAKE2b-256 of the file is " + toHex(d).substr(0, 16) + "..., catalog.json lists " +
                        toHex(b.digest).substr(0, 16) + "...");
      continue;
    }
    staged.addBlobAs(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), path, &b.key, &b.isa);
  }
  std::vector<std::string> files;
  if (!listBlobFiles(real, &files, err)) return false;
  for (const std::string& f : files)
    if (!listed.count(f)) staged.refuse(dir + "/" + f, "not listed in catalog.json", "never loaded");

  if (trust.require_signature) {
    // A signed catalog is one object: any blob that fails its check refuses the whole of it.
    for (const CatalogRefusal& r : staged.refusals_)
      if (r.kind != "not listed in catalog.json" && r.kind != "ISA not supported by this CPU") {
        *err = dir + ": signed catalog refused whole: " + staged.refusalSummary();
        return false;
      }
  }
  for (CatalogEntry& entry : staged.entries_) {
    if (find(entry.info.key, entry.info.isa) >= 0) {
      refuse(entry.source, "duplicate", "an already loaded blob is " + blobStem(entry.info.key, entry.info.isa));
      continue;
    }
    entries_.push_back(std::move(entry));
  }
  refusals_.insert(refusals_.end(), staged.refusals_.begin(), staged.refusals_.end());
  return true;
}

}  // namespace tileshade
