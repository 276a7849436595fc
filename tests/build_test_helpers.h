// tests/build_test_helpers.h — shared helpers of the permutation build tests (build_tests).
#pragma once
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "build_tools/blob_compiler.h"
#include "build_tools/process.h"
#include "tests/support/test_paths.h"

namespace tileshade::test {

inline std::string readText(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

inline void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

inline void appendText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::app) << text;
}

/// A scratch copy of the master shader folder: returns the include root (root/master_shader/...).
/// `append` is added at the end of master_shader.c.
inline std::string shaderCopy(const std::string& name, const std::string& append = "") {
  const std::string root = scratchDir(name);
  std::filesystem::copy(std::string(TILESHADE_SOURCE_DIR) + "/master_shader", root + "/master_shader",
                        std::filesystem::copy_options::recursive);
  if (!append.empty()) appendText(root + "/master_shader/master_shader.c", "\n" + append + "\n");
  return root;
}

/// A blob cache shared by the tests of one run (created fresh once per process).
inline const std::string& sharedBlobCache() {
  static const std::string dir = scratchDir("build-shared-cache");
  return dir;
}

inline build::BlobCompileRequest blobRequest(const std::string& root, const std::string& out, PermutationKey key,
                                             KernelIsa isa) {
  build::BlobCompileRequest r;
  r.key = key;
  r.isa = isa;
  r.source = root + "/master_shader/master_shader.c";
  r.include_dir = root;
  r.out_dir = out;
  return r;
}

/// A small canonical key that compiles quickly: MatStandard|LightPoint|DiffuseOnlyLights.
inline PermutationKey smallKey() {
  PermutationKey k;
  k.set(Feature::MatStandard);
  k.set(Feature::LightPoint);
  k.set(Feature::DiffuseOnlyLights);
  return k;
}

/// Runs the standalone tileshade-build with the given arguments.
inline build::ProcessResult runBuildTool(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {TILESHADE_BUILD_TOOL};
  argv.insert(argv.end(), args.begin(), args.end());
  return build::runProcess(argv);
}

}  // namespace tileshade::test
