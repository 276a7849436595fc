// build_tools/profile_keys.cpp — scene loading, classification through FrameRenderer, memo.
#include "build_tools/profile_keys.h"

#include <sys/stat.h>

#include <algorithm>
#include <filesystem>

#include "build_tools/build_record.h"
#include "build_tools/process.h"
#include "overlay_runtime/frame_renderer.h"
#include "permutations/content_hash.h"
#include "scene/atomic_file.h"
#include "scene/default_scene.h"

namespace tileshade::build {

namespace fs = std::filesystem;

namespace {

/// Hash of everything the profile depends on; *files_ok false when the scene is missing.
bool sceneHash(const std::string& scene, const std::vector<PermutationKey>& modes, uint64_t* hash,
               std::string* err) {
  ContentHash h;
  h.add("tileshade profile 1").add(featureTableHash());
  for (PermutationKey m : modes) h.add(uint64_t(m.bits));
  struct stat st;
  const std::string self = selfExecutable();
  if (stat(self.c_str(), &st) == 0)
    h.add(self).add(uint64_t(st.st_size)).add(uint64_t(st.st_mtim.tv_sec)).add(uint64_t(st.st_mtim.tv_nsec));
  if (scene == "default") {
    const DefaultSceneParams p;
    h.add("default").add(uint64_t(p.width)).add(uint64_t(p.height)).add(uint64_t(p.num_lights)).add(p.seed);
  } else {
    for (const char* f : {"/gbuffer.exr", "/lights.json"}) {
      std::string bytes;
      if (!readFileBytes(scene + f, 1u << 30, &bytes, err)) {
        *err = "profile scene '" + scene + "' must be 'default' or a directory with gbuffer.exr and lights.json (" +
               *err + ")";
        return false;
      }
      h.add(bytes);
    }
  }
  *hash = h.value();
  return true;
}

bool loadProfileScene(const std::string& scene, Scene* out, std::string* err) {
  if (scene == "default") {
    *out = makeDefaultScene(DefaultSceneParams{});
    return true;
  }
  return readGBufferExr(scene + "/gbuffer.exr", &out->gbuffer, err) &&
         readLightsJson(scene + "/lights.json", &out->lights, err);
}

}  // namespace

bool profileSceneKeys(const std::string& scene, const std::vector<PermutationKey>& modes,
                      const std::string& cache_dir, std::vector<PermutationKey>* keys, std::string* err) {
  uint64_t hash = 0;
  if (!sceneHash(scene, modes, &hash, err)) return false;
  const std::string memo = cache_dir.empty() ? "" : cache_dir + "/profiles/" + hex16(hash) + ".keys";
  std::string text, e;
  if (!memo.empty() && readFileBytes(memo, 1 << 24, &text, &e)) {
    std::vector<PermutationKey> got;
    size_t start = 0;
    bool good = text.rfind("#keys\n", 0) == 0;
    start = 6;
    while (good && start < text.size()) {
      const size_t end = text.find('\n', start);
      if (end == std::string::npos) break;
      const auto k = parseKey(text.substr(start, end - start), &e);
      if (!k) good = false;
      else got.push_back(*k);
      start = end + 1;
    }
    if (good) {
      keys->insert(keys->end(), got.begin(), got.end());
      return true;
    }
  }
  Scene s;
  if (!loadProfileScene(scene, &s, err)) {
    *err = "profile scene '" + scene + "': " + *err;
    return false;
  }
  std::vector<uint32_t> found;
  for (PermutationKey mode : modes) {
    RenderOptions o;  // RenderOptions{}: übershader mode, default culling and local store
    o.specular_sg = mode.has(Feature::SpecSg);
    auto renderer = FrameRenderer::create(o, err);
    if (!renderer) return false;
    HdrImage image;
    FrameStats stats;
    if (!renderer->render(s.gbuffer, s.lights, &image, &stats, err)) {
      *err = "profile scene '" + scene + "': " + *err;
      return false;
    }
    for (const auto& [bits, count] : stats.subtiles_per_key)
      if (count > 0) found.push_back(canonicalize(PermutationKey{bits}).bits);
  }
  std::sort(found.begin(), found.end());
  found.erase(std::unique(found.begin(), found.end()), found.end());
  text = "#keys\n";
  for (uint32_t b : found) {
    keys->push_back(PermutationKey{b});
    text += keyToId(PermutationKey{b}) + "\n";
  }
  if (!memo.empty()) {
    std::error_code ec;
    fs::create_directories(cache_dir + "/profiles", ec);
    writeBytesAtomically(memo, text, &e);  // best effort
  }
  return true;
}

}  // namespace tileshade::build
