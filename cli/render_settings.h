// cli/render_settings.h — the rendering flags shared by `render` and `bench`.
#pragma once
#include <string>
#include <vector>

#include "cli/arguments.h"
#include "overlay_runtime/catalog.h"
#include "overlay_runtime/render_options.h"

namespace tileshade::cli {

struct RenderSettings {
  std::string mode_name = "uber";
  bool reference = false;
  RenderOptions runtime;
};

std::vector<OptionSpec> renderSettingOptions();
/// The mode `render` uses without --mode.
const char* defaultModeName();
bool parseRenderSettings(const Arguments& args, RenderSettings* out, std::string* err);

}  // namespace tileshade::cli
