// cli/catalog_loading.cpp — trust options to api::DirectoryTrust, refusal summary, übershader fallback.
#include "cli/catalog_loading.h"

#include <algorithm>
#include <cstdio>

#include "api/catalog_impl.h"
#include "permutations/kernel_isa.h"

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
  PermutationKey mode;
  mode.set(Feature::SpecSg, specular == api::Specular::SphericalGaussian);
  const std::string uber_id = keyToId(uberKey(mode));
  // The ISAs the catalog holds blobs of, and the one a frame will run: --isa, else the most
  // preferred this CPU runs among those and the added übershaders' (FrameRenderer's chooseIsa).
  std::vector<std::string> with_blobs;
  std::string runs;
  if (KernelIsa forced; args.has("isa") && parseIsa(args.get("isa"), &forced)) runs = isaName(forced);  // or its -march
  for (KernelIsa isa : kernelIsasByPreference()) {
    const std::string name = isaName(isa);
    const bool held = !catalog.keyBits(name).empty();
    if (held) with_blobs.push_back(name);
    if (runs.empty() && cpuSupports(isa) && (held || std::count(added.begin(), added.end(), name))) runs = name;
  }
  std::string missing_uber;  // ISAs with blobs but no valid übershader, or any once blobs were refused
  for (const std::string& isa : added) {
    const bool held = std::count(with_blobs.begin(), with_blobs.end(), isa) > 0;
    if (held || !catalog.refusals().empty()) {
      missing_uber += (missing_uber.empty() ? "" : ", ") + isa;
    } else if (isa == runs && !with_blobs.empty()) {
      // A clean catalog of other ISAs only: every subtile would run the executable's übershader.
      std::fprintf(stderr,
                   "tileshade %s: warning: catalog %s holds no blobs for %s, the ISA this frame runs: every "
                   "subtile runs this executable's übershader (build the catalog with --isa %s, or render with "
                   "--isa %s)\n",
                   command.c_str(), dir.c_str(), isa.c_str(), isa.c_str(), with_blobs.front().c_str());
    }
    // Otherwise an ISA the catalog was not built for and the frame does not run: nothing to say.
  }
  if (!missing_uber.empty())
    std::fprintf(stderr,
                 "tileshade %s: warning: catalog %s has no valid übershader %s for %s: using this executable's own "
                 "(same bits)\n",
                 command.c_str(), dir.c_str(), uber_id.c_str(), missing_uber.c_str());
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
