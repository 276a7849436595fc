// tests/test_third_party_exr.cpp — every third-party EXR is rejected as a G-buffer, cleanly and quickly.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <vector>

#include <catch2/catch.hpp>

#include "scene/gbuffer.h"
#include "scene/hdr_image.h"
#include "tests/support/test_paths.h"

using namespace tileshade;
namespace fs = std::filesystem;

namespace {

std::string relativeTo(const std::string& s, const std::string& prefix) {
  std::string out = s;
  for (size_t at; (at = out.find(prefix)) != std::string::npos;) out.replace(at, prefix.size(), "");
  return out;
}

std::string cell(std::string s) {
  std::replace(s.begin(), s.end(), '|', '/');
  return s;
}

}  // namespace

TEST_CASE("third-party EXR files are all rejected as G-buffers with a clear error, within 10 s each",
          "[formats][third_party]") {
  const std::string root = test::sharedDataDir() + "/exr";
  if (!fs::is_directory(root)) {
    // The corpus is optional (it lives beside the clone, not in it); CTest reports this as skipped.
    test::skipTest(root + " is not present (clone without ../shared): the third-party EXR corpus is not run");
    return;
  }
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file()) files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  REQUIRE(files.size() > 50);

  const std::string report = test::scratchDir("third_party_exr") + "/third_party_exr_results.md";
  std::ofstream md(report);
  md << "| file | G-buffer reader | float reader | ms |\n|---|---|---|---|\n";
  double slowest = 0;
  for (const std::string& path : files) {
    const auto t0 = std::chrono::steady_clock::now();
    GBuffer g;
    std::string gerr;
    const bool gok = readGBufferExr(path, &g, &gerr);
    FloatImage img;
    std::string ferr;
    const bool fok = readFloatExr(path, &img, &ferr);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    slowest = std::max(slowest, ms);

    const std::string rel = relativeTo(path, root + "/");
    const std::string fres = fok ? "read " + std::to_string(img.width) + "x" + std::to_string(img.height)
                                 : "rejected: " + relativeTo(ferr, path + ": ");
    INFO(rel << " | G-buffer: " << (gok ? "ACCEPTED" : relativeTo(gerr, path + ": ")) << " | float: " << fres
             << " | " << ms << " ms");
    md << "| " << cell(rel) << " | " << cell(gok ? "ACCEPTED" : "rejected: " + relativeTo(gerr, path + ": "))
       << " | " << cell(fres) << " | " << int(std::lround(ms)) << " |\n";
    CHECK_FALSE(gok);
    CHECK_THAT(gerr, Catch::StartsWith(path + ": "));
    CHECK(gerr.find('\n') == std::string::npos);
    if (fok) {
      CHECK(img.width >= 1);
      CHECK(img.height >= 1);
      CHECK(img.rgba.size() == size_t(img.width) * size_t(img.height) * 4);
    } else {
      CHECK_THAT(ferr, Catch::StartsWith(path + ": "));
    }
    CHECK(ms < 10000.0);
  }
  md << "\nSlowest file: " << int(std::lround(slowest)) << " ms (both readers).\n";
}
