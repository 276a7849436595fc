// api/catalog_impl.h — what a public tileshade::api::Catalog holds: the runtime's validated catalog.
#pragma once
#include <memory>

#include "overlay_runtime/catalog.h"
#include "tileshade/catalog.h"

namespace tileshade::api {

struct Catalog::Impl {
  std::shared_ptr<const tileshade::Catalog> catalog;  ///< never null
};

}  // namespace tileshade::api
