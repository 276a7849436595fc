// cli/render_settings.h — the rendering flags of `render` and `watch`, parsed into the public
// renderer's options and catalog (include/tileshade/), and the runtime options they map to.
#pragma once
#include <string>
#include <vector>

#include "cli/commands.h"
#include "overlay_runtime/render_options.h"
#include "tileshade/catalog.h"
#include "tileshade/renderer.h"

namespace tileshade::cli {

struct RenderSettings {
  std::string mode_name = "uber";
  bool reference = false;
  api::RendererOptions options;  ///< what `render` creates its api::Renderer with
  api::Catalog catalog;          ///< --mode perm: the catalog the options name
  RenderOptions runtime;         ///< the same as runtime options (`watch` drives the runtime renderer)
};

std::vector<OptionSpec> renderSettingOptions();
/// The mode `render` uses without --mode.
const char* defaultModeName();
bool parseRenderSettings(const Arguments& args, RenderSettings* out, std::string* err);

}  // namespace tileshade::cli
