// api/catalog_impl.h — what a public tileshade::api::Catalog holds (the runtime's validated catalog),
// and the handle on a runtime catalog for in-tree tools (not installed).
#pragma once
#include <memory>

#include "overlay_runtime/catalog.h"
#include "tileshade/catalog.h"

namespace tileshade::api {

struct Catalog::Impl {
  std::shared_ptr<const tileshade::Catalog> catalog;  ///< never null
};

/// A public handle on a runtime catalog the project's own tools made (watch's live reload
/// publishes each generation through it); `catalog` must not be null.
Catalog publicCatalog(std::shared_ptr<const tileshade::Catalog> catalog);
/// The validated runtime catalog a public handle holds (never null): for the commands that
/// measure the runtime's internal variants (bench, error-report; docs/embedding.md).
std::shared_ptr<const tileshade::Catalog> runtimeCatalog(const Catalog& catalog);

}  // namespace tileshade::api
