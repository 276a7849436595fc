// cli/scene_loading.cpp — the shared --scene/--gbuffer/--lights options and their loading.
#include <filesystem>
#include <iostream>

#include "cli/commands.h"
#include "command_line/closest_name.h"

namespace tileshade::cli {

std::vector<OptionSpec> sceneOptions() {
  return {
      {"scene", "NAME|DIR", "'default' (built in) or a directory holding gbuffer.exr + lights.json (import-scene)"},
      {"gbuffer", "G.exr", "G-buffer file (with --lights)"},
      {"lights", "L.json", "lights file (with --gbuffer)"},
      {"width", "W", "default scene width in pixels (default 1280)"},
      {"height", "H", "default scene height in pixels (default 720)"},
      {"num-lights", "N", "default scene light count (default 1024)"},
      {"seed", "S", "default scene seed (default 1)"},
  };
}

bool loadScene(const Arguments& args, Scene* scene, std::string* label, std::string* err) {
  const bool files = args.has("gbuffer") || args.has("lights");
  if (files) {
    if (args.has("scene")) {
      *err = "give either --scene or --gbuffer/--lights, not both";
      return false;
    }
    if (!args.has("gbuffer") || !args.has("lights")) {
      *err = "--gbuffer and --lights go together";
      return false;
    }
    if (!readGBufferExr(args.get("gbuffer"), &scene->gbuffer, err)) return false;
    if (!readLightsJson(args.get("lights"), &scene->lights, err)) return false;
    *label = args.get("gbuffer");
    return true;
  }
  const std::string name = args.get("scene", "default");
  if (name != "default" && std::filesystem::is_directory(name)) {  // e.g. written by import-scene
    const std::string dir = (std::filesystem::path(name) / "").string();
    if (!readGBufferExr(dir + "gbuffer.exr", &scene->gbuffer, err)) return false;
    if (!readLightsJson(dir + "lights.json", &scene->lights, err)) return false;
    *label = dir + "gbuffer.exr";
    return true;
  }
  if (name != "default") {
    *err = "unknown scene '" + name + "'" + command_line::didYouMean(name, {"default"}) +
           ": the built-in scene is default; otherwise a directory with gbuffer.exr + lights.json";
    return false;
  }
  DefaultSceneParams p;
  long long w, h, n, s;
  if (!args.getInt("width", 1, 16384, p.width, &w, err) ||
      !args.getInt("height", 1, 16384, p.height, &h, err) ||
      !args.getInt("num-lights", 0, 65536, p.num_lights, &n, err) ||
      !args.getInt("seed", 0, (1LL << 62), (long long)p.seed, &s, err))
    return false;
  // Checked before the scene is generated: a size no writer accepts would otherwise cost the
  // whole scene's time and memory first.
  if (std::string why = gbufferSizeProblem(w, h); !why.empty()) {
    *err = "--width " + std::to_string(w) + " --height " + std::to_string(h) + ": " + why;
    return false;
  }
  p.width = int(w);
  p.height = int(h);
  p.num_lights = int(n);
  p.seed = uint64_t(s);
  *scene = makeDefaultScene(p);
  *label = "default " + std::to_string(p.width) + "x" + std::to_string(p.height);
  return true;
}

int fail(const std::string& command, const std::string& message) {
  std::cerr << "tileshade " << command << ": " << message << "\n";
  return 1;
}

}  // namespace tileshade::cli
