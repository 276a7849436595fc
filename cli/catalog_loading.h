// cli/catalog_loading.h — the perm catalog of `render`, `bench`, `error-report` (and `watch`): a
// trusted directory or the embedded blobs, through the public tileshade::api::Catalog, with the
// trust options, one summary line for refusals, and the executable's own übershader when a
// directory's are refused.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "overlay_runtime/catalog.h"
#include "tileshade/catalog.h"

namespace tileshade::cli {

/// --permutations, --trust-catalog, --require-signature.
std::vector<OptionSpec> catalogOptions();

/// Loads the catalog the options name for `specular`; warnings go to stderr prefixed with
/// `command`. Fails (with *err) on an untrusted or unsigned directory or a bad public key file.
bool loadCatalog(const Arguments& args, const std::string& command, api::Specular specular, api::Catalog* out,
                 std::string* err);
/// The same catalog as the runtime's (for the commands that drive the runtime renderer directly).
bool loadCatalog(const Arguments& args, const std::string& command, PermutationKey mode,
                 std::shared_ptr<Catalog>* out, std::string* err);

}  // namespace tileshade::cli
