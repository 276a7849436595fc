// cli/catalog_loading.cpp — trust options to CatalogTrust, refusal summary, übershader fallback.
#include "cli/catalog_loading.h"

#include <cstdio>

#include "permutations/trusted_files.h"
#include "scene/atomic_file.h"

namespace tileshade::cli {

std::vector<OptionSpec> catalogOptions() {
  return {
      {"permutations", "DIR", "catalog directory written by `tileshade build` (default: the embedded blobs)"},
      {"trust-catalog", "", "accept a catalog directory or files that group or others can write (native code!)"},
      {"require-signature", "PUB", "refuse the catalog unless catalog.sig verifies with this public key (keygen)"},
  };
}

bool loadCatalog(const Arguments& args, const std::string& command, PermutationKey mode,
                 std::shared_ptr<Catalog>* out, std::string* err) {
  auto catalog = std::make_shared<Catalog>();
  if (!args.has("permutations")) {
    if (args.has("require-signature") || args.has("trust-catalog")) {
      *err = "--require-signature and --trust-catalog apply to a --permutations DIR catalog (the embedded one is "
             "part of the executable)";
      return false;
    }
    catalog->addEmbedded();
    *out = catalog;
    return true;
  }
  const std::string dir = args.get("permutations");
  CatalogTrust trust;
  trust.trust_permissions = args.has("trust-catalog");
  if (args.has("require-signature")) {
    const std::string pub = args.get("require-signature");
    std::string text;
    if (!readFileBytes(pub, 4096, &text, err)) return false;
    if (!parsePublicKey(text, &trust.signer, err)) return *err = pub + ": " + *err, false;
    trust.require_signature = true;
  }
  if (!catalog->addDirectory(dir, err, trust)) return false;
  if (!catalog->refusals().empty())
    std::fprintf(stderr, "tileshade %s: warning: catalog %s: %s\n", command.c_str(), dir.c_str(),
                 catalog->refusalSummary().c_str());
  const std::vector<KernelIsa> added = catalog->addEmbeddedUbershaders(mode);
  if (!added.empty()) {
    std::string isas;
    for (KernelIsa isa : added) isas += std::string(isas.empty() ? "" : ", ") + isaName(isa);
    std::fprintf(stderr,
                 "tileshade %s: warning: catalog %s has no valid übershader %s for %s: using this executable's own "
                 "(same bits)\n",
                 command.c_str(), dir.c_str(), keyToId(uberKey(mode)).c_str(), isas.c_str());
  }
  *out = catalog;
  return true;
}

}  // namespace tileshade::cli
