// cli/catalog_loading.cpp — trust options to api::DirectoryTrust, refusal summary, übershader fallback.
#include "cli/catalog_loading.h"

#include <cstdio>

#include "api/catalog_impl.h"

namespace tileshade::cli {

std::vector<OptionSpec> catalogOptions() {
  return {
      {"permutations", "DIR", "catalog directory written by `tileshade build` (default: the embedded blobs)"},
      {"trust-catalog", "", "accept a catalog directory or files that group or others can write (native code!)"},
      {"require-signature", "PUB", "refuse the catalog unless catalog.sig verifies with this public key (keygen)"},
  };
}

bool loadCatalog(const Arguments& args, const std::string& command, api::Specular specular, api::Catalog* out,
                 std::string* err) {
  if (!args.has("permutations")) {
    if (args.has("require-signature") || args.has("trust-catalog")) {
      *err = "--require-signature and --trust-catalog apply to a --permutations DIR catalog (the embedded one is "
             "part of the executable)";
      return false;
    }
    *out = api::Catalog::embedded();
    return true;
  }
  const std::string dir = args.get("permutations");
  api::DirectoryTrust trust;
  trust.trust_permissions = args.has("trust-catalog");
  trust.require_signature_key = args.get("require-signature");
  api::Catalog catalog;
  if (!api::Catalog::fromDirectory(dir, trust, &catalog, err)) return false;
  if (const std::string refused = catalog.refusalSummary(); !refused.empty())
    std::fprintf(stderr, "tileshade %s: warning: catalog %s: %s\n", command.c_str(), dir.c_str(), refused.c_str());
  std::vector<std::string> added;
  *out = catalog.withExecutableUbershaders(specular, &added);
  // Worth a warning: an ISA the catalog holds blobs of but no übershader, or any ISA once blobs
  // were refused. A clean catalog with no blob of an ISA (a single-ISA build) simply gets the
  // executable's übershader there, silently.
  if (catalog.refusals().empty())
    std::erase_if(added, [&](const std::string& isa) { return catalog.keyBits(isa).empty(); });
  if (!added.empty()) {
    std::string isas;
    for (const std::string& isa : added) isas += (isas.empty() ? "" : ", ") + isa;
    PermutationKey mode;
    mode.set(Feature::SpecSg, specular == api::Specular::SphericalGaussian);
    std::fprintf(stderr,
                 "tileshade %s: warning: catalog %s has no valid übershader %s for %s: using this executable's own "
                 "(same bits)\n",
                 command.c_str(), dir.c_str(), keyToId(uberKey(mode)).c_str(), isas.c_str());
  }
  return true;
}

bool loadCatalog(const Arguments& args, const std::string& command, PermutationKey mode,
                 std::shared_ptr<Catalog>* out, std::string* err) {
  api::Catalog catalog;
  const api::Specular specular = mode.has(Feature::SpecSg) ? api::Specular::SphericalGaussian : api::Specular::Exact;
  if (!loadCatalog(args, command, specular, &catalog, err)) return false;
  *out = std::make_shared<Catalog>(*api::runtimeCatalog(catalog));
  return true;
}

}  // namespace tileshade::cli
