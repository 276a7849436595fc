// tests/test_blob_build.cpp — one permutation through blob_compiler/build-one: verified blobs,
// their .h/.o forms, the verifier's refusals, and the content cache.
#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>

#include "build_tools/blob_object.h"
#include "build_tools/build_one.h"
#include "build_tools/elf_verifier.h"
#include "tests/build_test_helpers.h"

namespace tileshade::test {
namespace {

namespace fs = std::filesystem;
using build::BlobStage;
using build::VerifyFailure;

/// Builds a variant of the master shader (code appended to master_shader.c) without a cache.
build::BuildOneResult buildVariant(const std::string& name, const std::string& append, uint64_t max_size = 0) {
  const std::string root = shaderCopy(name, append);
  build::BlobCompileRequest req = blobRequest(root, root + "/out", smallKey(), KernelIsa::Avx512);
  req.max_image_size = max_size;
  return build::buildOne(req, "");
}

void requireRefused(const build::BuildOneResult& r, VerifyFailure failure, const std::string& detail) {
  INFO(r.error << "\n" << r.compile.diagnostics);
  REQUIRE_FALSE(r.ok());
  CHECK(r.compile.failed_stage == BlobStage::Verify);
  CHECK(r.compile.verify_failure == failure);
  CHECK(r.error.find(detail) != std::string::npos);
  CHECK(r.error.find(keyToId(smallKey())) != std::string::npos);
}

}  // namespace

TEST_CASE("the übershader key builds on both ISAs into a parseable, relocation-free blob within the overlay area") {
  const std::string out = scratchDir("build-uber");
  build::Toolchain tc;
  std::string err;
  REQUIRE(build::findToolchain(&tc, &err));
  for (KernelIsa isa : {KernelIsa::Avx2, KernelIsa::Avx512}) {
    build::BlobCompileRequest req = blobRequest(TILESHADE_SOURCE_DIR, out, uberKey(PermutationKey{0}), isa);
    req.keep_dir = out + "/keep-" + isaName(isa);
    const build::BuildOneResult r = build::buildOne(req, "");
    INFO(r.error << r.compile.diagnostics);
    REQUIRE(r.ok());
    CHECK_FALSE(r.record.cached);
    const std::string bin = readText(out + "/" + req.stem() + ".bin");
    BlobInfo info;
    const uint8_t* code = nullptr;
    REQUIRE(parseBlob(reinterpret_cast<const uint8_t*>(bin.data()), bin.size(), uint32_t(defaultOverlayBytes()),
                      &info, &code) == BlobError::None);
    CHECK(info.key == uberKey(PermutationKey{0}));
    CHECK(info.isa == isa);
    CHECK(info.code_size <= defaultOverlayBytes());
    // The linked image has no relocation entries (re-verified from the kept ELF) ...
    const std::string elf = readText(req.keep_dir + "/" + req.stem() + ".elf");
    const build::VerifyReport v = build::verifyKernelImage(elf, build::kBlobEntrySymbol, defaultOverlayBytes());
    CHECK(v.ok());
    CHECK(v.relocation_entries == 0);
    CHECK(v.entry_offset == info.entry_offset);
    // ... and its code bytes are exactly what llvm-objcopy -O binary makes of it.
    const build::ProcessResult oc = build::runProcess({tc.objcopy, "-O", "binary", req.keep_dir + "/" + req.stem() + ".elf",
                                                       req.keep_dir + "/objcopy.raw"});
    REQUIRE(oc.exit_code == 0);
    CHECK(readText(req.keep_dir + "/objcopy.raw") == std::string(reinterpret_cast<const char*>(code), info.code_size));
  }
}

TEST_CASE("a blob's .h array and .o symbol hold exactly its .bin bytes") {
  const std::string out = scratchDir("build-forms");
  const build::BlobCompileRequest req = blobRequest(TILESHADE_SOURCE_DIR, out, smallKey(), KernelIsa::Avx512);
  const build::BuildOneResult r = build::buildOne(req, sharedBlobCache());
  INFO(r.error << r.compile.diagnostics);
  REQUIRE(r.ok());
  const std::string stem = req.stem(), symbol = build::blobSymbol(stem);
  CHECK(symbol == "ts_blob_k0241_avx512");
  const std::string bin = readText(out + "/" + stem + ".bin");
  REQUIRE(bin.size() == r.record.blob_size);

  const std::string h = readText(out + "/" + stem + ".h");
  CHECK(h.find("static const unsigned char " + symbol + "[") != std::string::npos);
  CHECK(h.find(keyToNames(smallKey())) != std::string::npos);
  std::string from_h;
  for (size_t at = h.find("0x", h.find('{')); at != std::string::npos && at < h.find('}'); at = h.find("0x", at + 4))
    from_h += char(std::stoi(h.substr(at + 2, 2), nullptr, 16));
  CHECK(from_h == bin);

  const std::string o = readText(out + "/" + stem + ".o");
  std::string from_o, size_bytes;
  REQUIRE(build::readObjectSymbol(o, symbol, &from_o));
  CHECK(from_o == bin);
  REQUIRE(build::readObjectSymbol(o, symbol + "_size", &size_bytes));
  uint64_t size = 0;
  REQUIRE(size_bytes.size() == 8);
  std::memcpy(&size, size_bytes.data(), 8);
  CHECK(size == bin.size());
}

TEST_CASE("verification refuses a variant with a writable global") {
  requireRefused(buildVariant("build-writable-data", "int ts_test_global = 1;"), VerifyFailure::WritableSection,
                 ".data");
  requireRefused(buildVariant("build-writable-bss",
                              "static int ts_counter;\n"
                              "__attribute__((visibility(\"default\"))) int ts_test_count(void) { return ++ts_counter; }"),
                 VerifyFailure::WritableSection, ".bss");
}

TEST_CASE("verification refuses a variant calling libm (expf) as an undefined symbol") {
  requireRefused(buildVariant("build-libm", "float expf(float);\n"
                                            "__attribute__((visibility(\"default\"))) float ts_test_exp(float x) "
                                            "{ return expf(x); }"),
                 VerifyFailure::UndefinedSymbol, "'expf'");
}

TEST_CASE("verification refuses a blob larger than the allowed image size, and writes nothing") {
  const build::BuildOneResult r = buildVariant("build-too-large", "", 1024);
  requireRefused(r, VerifyFailure::TooLarge, "overlay area (1024 bytes)");
  CHECK_FALSE(fs::exists(std::string(TILESHADE_BINARY_DIR) + "/test_scratch/build-too-large/out/k0241.avx512.bin"));
}

TEST_CASE("verification refuses the memset clang emits for a zero-initialised 1024-float local array") {
  requireRefused(buildVariant("build-memset",
                              "__attribute__((visibility(\"default\"))) float ts_test_zero(const float* in, "
                              "unsigned n, unsigned k) {\n"
                              "  float a[1024] = {0};\n"
                              "  for (unsigned i = 0; i < n && i < 1024; ++i) a[(i * 7u) & 1023u] = in[i];\n"
                              "  return a[k & 1023u];\n}"),
                 VerifyFailure::UndefinedSymbol, "'memset'");
}

TEST_CASE("the content cache: a second build of the same key compiles nothing and yields identical bytes") {
  const std::string root = shaderCopy("build-cache-again"), cache = scratchDir("build-cache-again-cache");
  const build::BlobCompileRequest req = blobRequest(root, root + "/out", smallKey(), KernelIsa::Avx512);
  const build::BuildOneResult first = build::buildOne(req, cache);
  REQUIRE(first.ok());
  CHECK_FALSE(first.record.cached);
  const std::string bin1 = readText(root + "/out/" + req.stem() + ".bin");
  fs::remove(root + "/out/" + req.stem() + ".bin");
  const build::BuildOneResult second = build::buildOne(req, cache);
  REQUIRE(second.ok());
  CHECK(second.record.cached);
  CHECK(second.compile.seconds == 0);  // no compile ran
  CHECK(second.record.source_hash == first.record.source_hash);
  CHECK(readText(root + "/out/" + req.stem() + ".bin") == bin1);
}

TEST_CASE("the content cache: an include touched without a preprocessed change hits, a changed line rebuilds") {
  const std::string root = shaderCopy("build-cache-include"), cache = scratchDir("build-cache-include-cache");
  const build::BlobCompileRequest req = blobRequest(root, root + "/out", smallKey(), KernelIsa::Avx512);
  const std::string include = root + "/master_shader/shading_constants.h";
  const build::BuildOneResult first = build::buildOne(req, cache);
  REQUIRE(first.ok());
  // Touched (new mtime) and given a comment: the preprocessed source is unchanged.
  fs::last_write_time(include, fs::file_time_type::clock::now());
  appendText(include, "/* a comment does not change the preprocessed source */\n");
  const build::BuildOneResult touched = build::buildOne(req, cache);
  REQUIRE(touched.ok());
  CHECK(touched.record.cached);
  CHECK(touched.record.source_hash == first.record.source_hash);
  // A real line: rebuilt, with another source hash.
  appendText(include, "typedef int ts_test_edit_t;\n");
  const build::BuildOneResult edited = build::buildOne(req, cache);
  INFO(edited.error << edited.compile.diagnostics);
  REQUIRE(edited.ok());
  CHECK_FALSE(edited.record.cached);
  CHECK(edited.record.source_hash != first.record.source_hash);
  // The depfile names the include, so ninja re-runs the edge when it changes.
  CHECK(readText(root + "/out/" + req.stem() + ".d").find("shading_constants.h") != std::string::npos);
}

}  // namespace tileshade::test
