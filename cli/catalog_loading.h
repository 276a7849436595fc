// cli/catalog_loading.h — the perm catalog of `render`, `bench` (and `watch`): a trusted directory or
// the embedded blobs, with the trust options, one summary line for refusals, and the executable's
// own übershader when a directory's are refused.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "cli/arguments.h"
#include "overlay_runtime/catalog.h"

namespace tileshade::cli {

/// --permutations, --trust-catalog, --require-signature.
std::vector<OptionSpec> catalogOptions();

/// Loads the catalog the options name for specular `mode`; warnings go to stderr prefixed with
/// `command`. Fails (with *err) on an untrusted or unsigned directory or a bad public key file.
bool loadCatalog(const Arguments& args, const std::string& command, PermutationKey mode,
                 std::shared_ptr<Catalog>* out, std::string* err);

}  // namespace tileshade::cli
