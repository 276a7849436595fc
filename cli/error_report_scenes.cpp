// cli/error_report_scenes.cpp — the hard-case scenes of `tileshade error-report` (seed 11 through its files, far from the origin).
#include <algorithm>
#include <filesystem>

#include <unistd.h>

#include <glm/gtc/matrix_transform.hpp>

#include "cli/error_report.h"

namespace tileshade::cli {

namespace {

// The same scene seen from a world origin `shift` away: every light, clip plane and the camera
// moved by it (SHADING_REFERENCE §5, precision far from the origin); the image is unchanged.
Scene shiftedScene(Scene s, const glm::dvec3& shift) {
  const glm::dmat4 back = glm::translate(glm::dmat4(1.0), -shift);
  s.gbuffer.camera.world_to_camera = s.gbuffer.camera.world_to_camera * back;
  s.gbuffer.camera.world_to_ndc = s.gbuffer.camera.world_to_ndc * back;
  for (Light& l : s.lights.lights) {
    l.position += shift;
    l.end += shift;
    for (int i = 0; i < l.num_clip_planes; ++i)
      l.clip_planes[i].w -= glm::dot(glm::dvec3(l.clip_planes[i]), shift);
  }
  return s;
}

}  // namespace

bool errorReportHardCases(const DefaultSceneParams& base, int max_width, int max_height,
                          std::vector<NamedScene>* out, std::string* err) {
  DefaultSceneParams s11;
  s11.width = max_width;
  s11.height = max_height;
  s11.seed = 11;
  // Through its files, as `export-scene` writes them (the EXR stores the camera in float, which
  // moves the picture): at 640x360 the scene of issue 11 exactly.
  NamedScene exported{"seed11",
                      "hard case: export-scene --width " + std::to_string(max_width) + " --height " +
                          std::to_string(max_height) + " --seed 11 (issue 11)",
                      {}};
  const std::filesystem::path tmp =
      std::filesystem::temp_directory_path() / ("tileshade-error-report-" + std::to_string(::getpid()));
  std::error_code ec;
  std::filesystem::create_directories(tmp, ec);
  const Scene s11_scene = makeDefaultScene(s11);
  const bool ok = !ec && writeGBufferExr((tmp / "gbuffer.exr").string(), s11_scene.gbuffer, err) &&
                  writeLightsJson((tmp / "lights.json").string(), s11_scene.lights, err) &&
                  readGBufferExr((tmp / "gbuffer.exr").string(), &exported.scene.gbuffer, err) &&
                  readLightsJson((tmp / "lights.json").string(), &exported.scene.lights, err);
  std::filesystem::remove_all(tmp, ec);
  if (!ok) {
    *err = "seed 11 scene through " + tmp.string() + ": " + *err;
    return false;
  }
  out->push_back(std::move(exported));
  DefaultSceneParams far = base;
  far.width = std::min(base.width, max_width);
  far.height = std::min(base.height, max_height);
  out->push_back({"far_origin", "hard case: default scene 20 km from the world origin",
                  shiftedScene(makeDefaultScene(far), glm::dvec3(2.0e4, 0.0, 1.2e4))});
  errorReportSyntheticHardCases(max_width, max_height, out);
  return true;
}

}  // namespace tileshade::cli
