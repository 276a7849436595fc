// tests/test_layering.cpp — the layers include only headers of the layers below them (README,
// "Layout"): an include of a layer above, or of a sibling, fails with the file, line and header.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>

#include "support/test_paths.h"

namespace fs = std::filesystem;

namespace {

struct Layer {
  std::set<std::string> may_include;           ///< whole layers below (its own is always allowed)
  std::set<std::string> may_include_headers;   ///< single headers of other layers, each with a reason below
};

// The one table of the layer order. Single-header exception:
//   tileshade/embedded_blobs.h — the contract between generated code (build_tools) and the runtime.
//   tileshade/optimisations.def — the one table of the switchable optimisations, which the public
//     enum and the runtime's switches (overlay_runtime/optimisations.cpp) both expand.
//   tileshade/subtile_record.def — the one list of a recorded subtile's fields, which the public
//     and the runtime's SubtileRecord both expand.
// command_line/ (the one option parser, and the "did you mean" of every unknown name) is a leaf
// layer below every layer with a command or a user-facing name (scene's lights JSON,
// permutations' feature names).
// build_tools/ and overlay_runtime/ are siblings: neither includes the other; what both need lives
// in permutations/ (the superset rule, the probe protocol). What uses both is a layer above them:
// live_reload/ (the watch loop), api_build/, cli/ (the executables; tileshade-build hands the build
// the runtime's scene key counter and answers the runtime's probe child).
const std::map<std::string, Layer>& layers() {
  static const std::map<std::string, Layer> table = {
      {"master_shader", {{}, {}}},
      {"permutations", {{"master_shader", "command_line"}, {}}},
      {"scene", {{"master_shader", "command_line"}, {}}},
      {"reference", {{"master_shader", "scene"}, {}}},
      {"scene_import", {{"master_shader", "scene"}, {}}},
      {"command_line", {{}, {}}},
      {"overlay_runtime",
       {{"master_shader", "permutations", "scene", "command_line"},
        {"tileshade/embedded_blobs.h", "tileshade/optimisations.def", "tileshade/subtile_record.def"}}},
      {"api", {{"master_shader", "permutations", "scene", "reference", "overlay_runtime", "tileshade"}, {}}},
      {"build_tools", {{"master_shader", "permutations", "scene", "command_line"}, {"tileshade/embedded_blobs.h"}}},
      {"api_build", {{"master_shader", "permutations", "scene", "overlay_runtime", "build_tools", "tileshade"}, {}}},
      {"live_reload",
       {{"master_shader", "permutations", "scene", "overlay_runtime", "build_tools", "command_line"}, {}}},
      {"cli",
       {{"master_shader", "permutations", "scene", "reference", "scene_import", "overlay_runtime", "api", "build_tools",
         "api_build", "live_reload", "command_line", "tileshade"},
        {}}},
      {"include/tileshade", {{"tileshade"}, {}}},
  };
  return table;
}

/// The layer a project include names ("overlay_runtime/x.h" -> "overlay_runtime"), or "".
std::string layerOf(const std::string& header) {
  const size_t slash = header.find('/');
  return slash == std::string::npos ? "" : header.substr(0, slash);
}

/// Every violation in the tree as "file:line: includes header".
std::vector<std::string> violations(const fs::path& root) {
  std::vector<std::string> out;
  const std::regex include_re(R"re(^\s*#\s*include\s*"([^"]+)")re");
  for (const auto& [dir, layer] : layers()) {
    const std::string self = dir == "include/tileshade" ? "tileshade" : dir;
    for (const auto& entry : fs::recursive_directory_iterator(root / dir)) {
      const std::string ext = entry.path().extension().string();
      if (!entry.is_regular_file() || (ext != ".h" && ext != ".cpp" && ext != ".c" && ext != ".inc" && ext != ".def"))
        continue;
      std::ifstream in(entry.path());
      std::string line;
      for (int n = 1; std::getline(in, line); ++n) {
        std::smatch m;
        if (!std::regex_search(line, m, include_re)) continue;
        const std::string header = m[1], target = layerOf(header);
        if (target.empty() || target == self || layer.may_include.count(target) || layer.may_include_headers.count(header))
          continue;
        if (!layers().count(target) && target != "tileshade") continue;  // e.g. "generated/..."
        out.push_back(fs::relative(entry.path(), root).string() + ":" + std::to_string(n) + ": includes " + header);
      }
    }
  }
  return out;
}

}  // namespace

TEST_CASE("no layer includes a header of a layer above it or of a sibling", "[layers]") {
  const std::vector<std::string> found = violations(TILESHADE_SOURCE_DIR);
  for (const std::string& v : found) UNSCOPED_INFO(v);
  CHECK(found.empty());
}

TEST_CASE("the layering check finds an include of a layer above or of a sibling", "[layers]") {
  // A scratch tree of empty layers, four files each given an include it may not have.
  const fs::path root = tileshade::test::scratchDir("layering");
  for (const auto& [dir, layer] : layers()) fs::create_directories(root / dir);
  std::ofstream(root / "permutations" / "x.h") << "#include \"master_shader/kernel_abi.h\"\n#include \"overlay_runtime/catalog.h\"\n";
  std::ofstream(root / "overlay_runtime" / "y.cpp") << "#include \"build_tools/embedded_blobs.h\"\n";
  std::ofstream(root / "include/tileshade" / "z.h") << "#include \"scene/gbuffer.h\"\n";
  std::ofstream(root / "build_tools" / "w.cpp")
      << "#include \"permutations/superset_rule.h\"\n#include \"overlay_runtime/catalog.h\"\n";
  std::vector<std::string> found = violations(root);
  std::sort(found.begin(), found.end());
  fs::remove_all(root);
  REQUIRE(found.size() == 4);
  CHECK(found[0] == "build_tools/w.cpp:2: includes overlay_runtime/catalog.h");
  CHECK(found[1] == "include/tileshade/z.h:1: includes scene/gbuffer.h");
  CHECK(found[2] == "overlay_runtime/y.cpp:1: includes build_tools/embedded_blobs.h");
  CHECK(found[3] == "permutations/x.h:2: includes overlay_runtime/catalog.h");
}
