// build_tools/profile_keys.cpp — scene loading, classification through FrameRenderer, memo.
#include "build_tools/profile_keys.h"

#include <sys/stat.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>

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
  h.add("tileshade profile 2").add(featureTableHash());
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

namespace {

/// The memo: "#keys 2", then one "KEY MODE SUBTILES" line per key (ids and a count).
bool parseMemo(const std::string& text, std::vector<ProfiledKey>* out) {
  if (text.rfind("#keys 2\n", 0) != 0) return false;
  size_t start = 8;
  std::string e;
  while (start < text.size()) {
    const size_t end = text.find('\n', start);
    if (end == std::string::npos) return false;
    const std::string line = text.substr(start, end - start);
    start = end + 1;
    const size_t s1 = line.find(' '), s2 = line.rfind(' ');
    if (s1 == std::string::npos || s2 == s1) return false;
    const auto k = parseKey(line.substr(0, s1), &e);
    const auto m = parseKey(line.substr(s1 + 1, s2 - s1 - 1), &e);
    char* stop = nullptr;
    const unsigned long long n = std::strtoull(line.c_str() + s2 + 1, &stop, 10);
    if (!k || !m || *stop != '\0') return false;
    out->push_back({*m, *k, n});
  }
  return true;
}

}  // namespace

bool profileSceneKeys(const std::string& scene, const std::vector<PermutationKey>& modes,
                      const std::string& cache_dir, std::vector<ProfiledKey>* keys, std::string* err) {
  uint64_t hash = 0;
  if (!sceneHash(scene, modes, &hash, err)) return false;
  const std::string memo = cache_dir.empty() ? "" : cache_dir + "/profiles/" + hex16(hash) + ".keys";
  std::string text, e;
  if (!memo.empty() && readFileBytes(memo, 1 << 24, &text, &e)) {
    std::vector<ProfiledKey> got;
    if (parseMemo(text, &got)) {
      keys->insert(keys->end(), got.begin(), got.end());
      return true;
    }
  }
  Scene s;
  if (!loadProfileScene(scene, &s, err)) {
    *err = "profile scene '" + scene + "': " + *err;
    return false;
  }
  std::vector<ProfiledKey> found;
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
    std::map<uint32_t, uint64_t> counts;  // the runtime's keys are canonical; canonicalised again for old tables
    for (const auto& [bits, count] : stats.subtiles_per_key)
      if (count > 0) counts[canonicalize(PermutationKey{bits}).bits] += count;
    for (const auto& [bits, count] : counts) found.push_back({mode, PermutationKey{bits}, count});
  }
  text = "#keys 2\n";
  for (const ProfiledKey& p : found) {
    keys->push_back(p);
    text += keyToId(p.key) + " " + keyToId(p.mode) + " " + std::to_string(p.subtiles) + "\n";
  }
  if (!memo.empty()) {
    std::error_code ec;
    fs::create_directories(cache_dir + "/profiles", ec);
    writeBytesAtomically(memo, text, &e);  // best effort
  }
  return true;
}

}  // namespace tileshade::build
