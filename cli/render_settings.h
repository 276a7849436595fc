// cli/render_settings.h — the rendering flags of `render` and `watch`, parsed into the public
// renderer's options and catalog (include/tileshade/).
#pragma once
#include <string>
#include <vector>

#include "cli/commands.h"
#include "tileshade/catalog.h"
#include "tileshade/renderer.h"

namespace tileshade::cli {

struct RenderSettings {
  std::string mode_name = "uber";
  bool reference = false;
  api::RendererOptions options;  ///< what `render` and `watch` create their api::Renderer with
  api::Catalog catalog;          ///< --mode perm: the catalog the options name
};

std::vector<OptionSpec> renderSettingOptions();
/// The mode `render` uses without --mode.
const char* defaultModeName();
bool parseRenderSettings(const Arguments& args, RenderSettings* out, std::string* err);
/// `--disable help`: prints each optimisation of tileshade/optimisations.def (its flag, what it
/// does, what the frame does without it, whether that is the same bits) and returns true; the
/// command then exits 0 without rendering.
bool printDisableHelp(const Arguments& args);

}  // namespace tileshade::cli
