// tests/test_source_scanner.cpp — the libclang scan of PERM_* macros on the real master shader and on edited copies.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "build_tools/source_scanner.h"
#include "permutations/permutation_key.h"
#include "tests/support/test_paths.h"

namespace fs = std::filesystem;
using tileshade::MacroUse;
using tileshade::ScanResult;

namespace {

const std::string kRoot = TILESHADE_SOURCE_DIR;

ScanResult scan(const std::string& root) {
  ScanResult r;
  std::string err;
  REQUIRE(tileshade::scanMasterShader(root + "/master_shader/master_shader.c", {root}, {}, &r, &err));
  INFO(err);
  return r;
}

/// A scratch copy of the master_shader/ folder; returns the copy's project root.
std::string copyShader(const std::string& name) {
  const std::string root = tileshade::test::scratchDir("scan_" + name);
  fs::copy(kRoot + "/master_shader", root + "/master_shader", fs::copy_options::recursive);
  return root;
}

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

/// Replaces the first occurrence of `from` at or after the first `anchor`; returns its 1-based line.
unsigned replaceOnce(const std::string& path, const std::string& anchor, const std::string& from,
                     const std::string& to) {
  std::string text = readText(path);
  const size_t a = text.find(anchor);
  REQUIRE(a != std::string::npos);
  const size_t at = text.find(from, a);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), to);
  writeText(path, text);
  return unsigned(std::count(text.begin(), text.begin() + long(at), '\n')) + 1;
}

bool hasUndeclared(const ScanResult& r, const std::string& macro, const std::string& file, unsigned line) {
  for (const MacroUse& u : r.undeclared)
    if (u.macro == macro && u.file == file && u.line == line) return true;
  return false;
}

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

}  // namespace

TEST_CASE("scanMasterShader finds the real master shader clean", "[scan]") {
  const ScanResult r = scan(kRoot);
  for (const std::string& d : r.diagnostics) UNSCOPED_INFO(d);
  CHECK(r.diagnostics.empty());
  CHECK(r.undeclared.empty());
  CHECK(r.definitions.empty());
  CHECK(r.clean());
  REQUIRE(!r.uses.empty());
  for (const MacroUse& u : r.uses) {
    INFO(u.file << ":" << u.line << " " << u.macro);
    CHECK(tileshade::findFeatureByMacro(u.macro) != nullptr);
  }
  const std::string dir = kRoot + "/master_shader/";
  CHECK(contains(r.includes, dir + "surface.inc"));
  CHECK(contains(r.includes, dir + "shade_light.inc"));
  CHECK(contains(r.includes, dir + "kernel_abi.h"));
  CHECK(contains(r.includes, dir + "simd.h"));
  CHECK(std::is_sorted(r.includes.begin(), r.includes.end()));
  CHECK(std::find(r.include_edges.begin(), r.include_edges.end(),
                  std::make_pair(dir + "kernel_math.h", dir + "simd.h")) != r.include_edges.end());
  // Uses both in conditions and in code (s->any_skin = PERM_MAT_SKIN && ...).
  bool cond = false, code = false;
  for (const MacroUse& u : r.uses) (u.in_condition ? cond : code) = true;
  CHECK(cond);
  CHECK(code);
}

TEST_CASE("scanMasterShader reports a misspelled macro in an #if with its file and line", "[scan]") {
  const std::string root = copyShader("typo_if");
  const std::string inc = root + "/master_shader/surface.inc";
  const unsigned line = replaceOnce(inc, "#if PERM_MAT_SKIN", "PERM_MAT_SKIN", "PERM_MATERAIL_SKIN");
  const ScanResult r = scan(root);
  REQUIRE(r.undeclared.size() == 1);
  CHECK(hasUndeclared(r, "PERM_MATERAIL_SKIN", inc, line));
  CHECK(r.undeclared[0].column == 5);
  CHECK(r.undeclared[0].in_condition);
  CHECK(r.undeclared[0].active);  // evaluated (to 0: clang's -Wundef error), though it skips its branch
  CHECK(r.undeclared[0].suggestion == "PERM_MAT_SKIN");
  CHECK(!r.clean());
}

TEST_CASE("scanMasterShader finds a misspelled macro inside an inactive branch", "[scan]") {
  const std::string root = copyShader("typo_inactive");
  const std::string inc = root + "/master_shader/shade_light.inc";
  // The exact-specular branch is inactive when every feature (PERM_SPEC_SG too) is 1.
  std::string text = readText(inc);
  const size_t at = text.find("#if PERM_SPEC_SG");
  REQUIRE(at != std::string::npos);
  const size_t els = text.find("#else\n", at);
  REQUIRE(els != std::string::npos);
  text.insert(els + 6, "  (void)(PERM_SPECULR_LIGHTS);\n");
  const unsigned line = unsigned(std::count(text.begin(), text.begin() + long(els), '\n')) + 2;
  // And a condition inside #if 0 at the end of the file.
  text += "#if 0\n#if PERM_TYPO_IN_IF0\n#endif\n#endif\n";
  const unsigned line0 = unsigned(std::count(text.begin(), text.end(), '\n')) - 2;
  writeText(inc, text);
  const ScanResult r = scan(root);
  CHECK(hasUndeclared(r, "PERM_SPECULR_LIGHTS", inc, line));
  CHECK(hasUndeclared(r, "PERM_TYPO_IN_IF0", inc, line0));
  for (const MacroUse& u : r.undeclared) CHECK(!u.active);
  CHECK(r.diagnostics.empty());  // clang never sees skipped code
}

TEST_CASE("scanMasterShader finds a misspelled macro used in code", "[scan]") {
  const std::string root = copyShader("typo_code");
  const std::string inc = root + "/master_shader/surface.inc";
  const unsigned line = replaceOnce(inc, "s->any_fol =", "PERM_MAT_FOLIAGE", "PERM_MAT_FOILAGE");
  const ScanResult r = scan(root);
  REQUIRE(r.undeclared.size() == 1);
  CHECK(hasUndeclared(r, "PERM_MAT_FOILAGE", inc, line));
  CHECK(!r.undeclared[0].in_condition);
  CHECK(r.undeclared[0].suggestion == "PERM_MAT_FOLIAGE");
  CHECK(!r.diagnostics.empty());  // also an undeclared identifier for clang
}

TEST_CASE("scanMasterShader rejects a #define of a feature macro in the shader", "[scan]") {
  const std::string root = copyShader("define");
  const std::string src = root + "/master_shader/master_shader.c";
  const unsigned line = replaceOnce(src, "#ifndef TS_KERNEL_ENTRY", "#ifndef TS_KERNEL_ENTRY",
                                    "#define PERM_MAT_SKIN 1\n#ifndef TS_KERNEL_ENTRY");
  const ScanResult r = scan(root);
  REQUIRE(r.definitions.size() == 1);
  CHECK(r.definitions[0].macro == "PERM_MAT_SKIN");
  CHECK(r.definitions[0].file == src);
  CHECK(r.definitions[0].line == line);
  CHECK(!r.clean());
}

TEST_CASE("scanMasterShader includes an extra included file in the include graph", "[scan]") {
  const std::string root = copyShader("extra_include");
  const std::string extra = root + "/master_shader/extra_terms.inc";
  writeText(extra, "/* test */\n#if PERM_SKY\n#endif\n");
  // And one included only from an inactive branch: still a file to track.
  const std::string hidden = root + "/master_shader/hidden.inc";
  writeText(hidden, "#if PERM_HIDDEN_TYPO\n#endif\n");
  const std::string src = root + "/master_shader/master_shader.c";
  replaceOnce(src, "#include \"master_shader/store_quad.inc\"", "#include \"master_shader/store_quad.inc\"",
              "#include \"master_shader/store_quad.inc\"\n#include \"master_shader/extra_terms.inc\"\n"
              "#if !PERM_SKY\n#include \"hidden.inc\"\n#endif");
  const ScanResult r = scan(root);
  CHECK(contains(r.includes, extra));
  CHECK(contains(r.includes, hidden));
  CHECK(std::find(r.include_edges.begin(), r.include_edges.end(), std::make_pair(src, extra)) !=
        r.include_edges.end());
  CHECK(hasUndeclared(r, "PERM_HIDDEN_TYPO", hidden, 1));
  CHECK(r.diagnostics.empty());
}

TEST_CASE("scanMasterShader lists a table feature the copy never tests as unused", "[scan]") {
  const std::string root = copyShader("unused");
  // The copy's two tests of PERM_LIGHT_LINE (the shaded-types mask and the segment's light vector)
  // become constants.
  replaceOnce(root + "/master_shader/master_shader.c", "(uint32_t)PERM_LIGHT_LINE", "(uint32_t)PERM_LIGHT_LINE", "0u");
  replaceOnce(root + "/master_shader/shade_light.inc", "PERM_LIGHT_LINE &&", "PERM_LIGHT_LINE &&", "0 &&");
  const ScanResult r = scan(root);
  CHECK(contains(r.unused_features, "PERM_LIGHT_LINE"));
  CHECK(!contains(scan(kRoot).unused_features, "PERM_LIGHT_LINE"));
  CHECK(r.undeclared.empty());
}

TEST_CASE("scanMasterShader warns about #ifdef of a feature macro", "[scan]") {
  const std::string root = copyShader("ifdef");
  const std::string inc = root + "/master_shader/store_quad.inc";
  const unsigned line = replaceOnce(inc, "#if PERM_SKY", "#if PERM_SKY", "#ifdef PERM_SKY");
  const ScanResult r = scan(root);
  REQUIRE(r.defined_tests.size() == 1);
  CHECK(r.defined_tests[0].file == inc);
  CHECK(r.defined_tests[0].line == line);
  CHECK(r.clean());  // a warning, not an error
}

TEST_CASE("nearestFeatureMacro suggests close names only", "[scan]") {
  CHECK(tileshade::nearestFeatureMacro("PERM_MATERAIL_SKIN") == "PERM_MAT_SKIN");
  CHECK(tileshade::nearestFeatureMacro("PERM_LIGHT_PIONT") == "PERM_LIGHT_POINT");
  CHECK(tileshade::nearestFeatureMacro("PERM_QQQQQQQQQQQQQQ").empty());
}

TEST_CASE("scanMasterShader marks as active only the conditions the preprocessor evaluated", "[scan]") {
  const std::string root = copyShader("active");
  const std::string inc = root + "/master_shader/store_quad.inc";
  writeText(inc, readText(inc) +
                     "#if 0\n#if PERM_Q_NESTED\n#endif\n#elif PERM_Q_ELIF1\n#elif PERM_Q_ELIF2\n#endif\n"
                     "#if 1\n#elif PERM_Q_AFTER_TAKEN\n#endif\n");
  const ScanResult r = scan(root);
  std::map<std::string, bool> active;
  for (const MacroUse& u : r.undeclared) active[u.macro] = u.active;
  REQUIRE(active.size() == 4);
  CHECK(!active["PERM_Q_NESTED"]);
  CHECK(active["PERM_Q_ELIF1"]);
  CHECK(active["PERM_Q_ELIF2"]);
  CHECK(!active["PERM_Q_AFTER_TAKEN"]);
}
