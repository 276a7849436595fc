// tests/test_blob_probe.cpp — the child-process probe of fresh blobs (build_tools/blob_probe.h):
// real bad kernels, built through the real toolchain or patched from a valid blob, are each
// refused with their reason while this (the renderer's) process carries on.
#include <catch2/catch.hpp>

#include <filesystem>

#include "build_tools/blob_probe.h"
#include "build_tools/build_one.h"
#include "tests/build_test_helpers.h"

namespace tileshade::test {
namespace {

using build::ProbeOutcome;

const std::vector<std::string> kProbeTool = {TILESHADE_BUILD_TOOL};

/// The übershader blob of smallKey()'s mode, built from the tree through the shared cache.
const std::string& uberBlob() {
  static const std::string path = [] {
    const std::string out = scratchDir("probe-uber");
    const build::BlobCompileRequest req = blobRequest(TILESHADE_SOURCE_DIR, out, uberKey(PermutationKey{}), KernelIsa::Avx512);
    const build::BuildOneResult r = build::buildOne(req, sharedBlobCache());
    INFO(r.error << r.compile.diagnostics);
    REQUIRE(r.ok());
    return out + "/" + req.stem() + ".bin";
  }();
  return path;
}

/// Builds smallKey() from a copy of master_shader/ whose master_shader.c is `source` (the real
/// shader stays available as master_shader/real_shader.c); returns the .bin path.
std::string buildKernel(const std::string& name, const std::string& source) {
  const std::string root = shaderCopy(name);
  std::filesystem::rename(root + "/master_shader/master_shader.c", root + "/master_shader/real_shader.c");
  writeText(root + "/master_shader/master_shader.c", source);
  const build::BlobCompileRequest req = blobRequest(root, root + "/out", smallKey(), KernelIsa::Avx512);
  const build::BuildOneResult r = build::buildOne(req, "");
  INFO(r.error << r.compile.diagnostics);
  REQUIRE(r.ok());  // each of these kernels passes verification: only running it shows the fault
  return root + "/out/" + req.stem() + ".bin";
}

/// A kernel whose entry runs `body` (the real kernel is ts_real_kernel).
std::string kernelSource(const std::string& body) {
  return "#include \"master_shader/kernel_abi.h\"\n"
         "#undef TS_KERNEL_ENTRY\n#define TS_KERNEL_ENTRY ts_real_kernel\n"
         "#include \"master_shader/real_shader.c\"\n"
         "__attribute__((visibility(\"default\"))) void ts_shade_subtile(const ts_SubtileJob* job) {\n" +
         body + "\n}\n";
}

build::ProbeVerdict probe(const std::string& blob, double limit = 2.0) {
  return build::probeBlob(kProbeTool, blob, uberBlob(), limit);
}

}  // namespace

TEST_CASE("probe: a blob built from the tree passes, identical to the übershader") {
  const std::string out = scratchDir("probe-good");
  const build::BlobCompileRequest req = blobRequest(TILESHADE_SOURCE_DIR, out, smallKey(), KernelIsa::Avx512);
  REQUIRE(build::buildOne(req, sharedBlobCache()).ok());
  const build::ProbeVerdict v = probe(out + "/" + req.stem() + ".bin");
  INFO(v.reason);
  CHECK(v.outcome == ProbeOutcome::Passed);
  CHECK(v.reason.find("identical") != std::string::npos);
}

TEST_CASE("probe: a kernel that loops forever is killed at the time limit and refused") {
  const build::ProbeVerdict v = probe(buildKernel("probe-loop", kernelSource("(void)job;\nfor (;;) __asm__ volatile(\"\");")), 1.0);
  INFO(v.reason);
  CHECK(v.outcome == ProbeOutcome::TimedOut);
  CHECK(v.seconds < 5.0);  // the limit held (1 s): not a speed assertion, a hang check
}

TEST_CASE("probe: a kernel writing through a null pointer is refused as SIGSEGV") {
  const build::ProbeVerdict v =
      probe(buildKernel("probe-null", kernelSource("ts_real_kernel(job);\n*(volatile uint32_t*)(uintptr_t)job->reserved = 1u;")));
  INFO(v.reason);
  CHECK(v.outcome == ProbeOutcome::Crashed);
  CHECK(v.reason.find("SIGSEGV") != std::string::npos);
  CHECK(v.reason.find("probe subtile 0") != std::string::npos);  // the child's own line names the subtile
}

TEST_CASE("probe: a kernel executing an illegal instruction is refused as SIGILL") {
  const build::ProbeVerdict v = probe(buildKernel("probe-trap", kernelSource("(void)job;\n__builtin_trap();")));
  INFO(v.reason);
  CHECK(v.outcome == ProbeOutcome::Crashed);
  CHECK(v.reason.find("SIGILL") != std::string::npos);
}

TEST_CASE("probe: a kernel whose output differs from the übershader's by one bit is refused, naming the pixel") {
  const build::ProbeVerdict v = probe(buildKernel(
      "probe-bit", kernelSource("ts_real_kernel(job);\nif (job->pass & TS_PASS_LAST) job->out_rgba[5 * 4 + 1] ^= 1u;")));
  INFO(v.reason);
  CHECK(v.outcome == ProbeOutcome::Differs);
  CHECK(v.reason.find("pixel (5,0) channel G") != std::string::npos);
}

TEST_CASE("probe: a kernel writing one word before its output is refused") {
  const build::ProbeVerdict v =
      probe(buildKernel("probe-outside", kernelSource("ts_real_kernel(job);\njob->out_rgba[-1] = 7u;")));
  INFO(v.reason);
  CHECK(v.outcome == ProbeOutcome::WroteOutside);
}

TEST_CASE("probe: a valid blob whose entry bytes are patched to ud2 (checksums fixed) is refused as SIGILL") {
  const std::string out = scratchDir("probe-patched");
  const build::BlobCompileRequest req = blobRequest(TILESHADE_SOURCE_DIR, out, smallKey(), KernelIsa::Avx512);
  REQUIRE(build::buildOne(req, sharedBlobCache()).ok());
  const std::string bin = readText(out + "/" + req.stem() + ".bin");
  BlobInfo info;
  const uint8_t* code = nullptr;
  REQUIRE(parseBlob(reinterpret_cast<const uint8_t*>(bin.data()), bin.size(), 1u << 20, &info, &code) == BlobError::None);
  std::string patched(reinterpret_cast<const char*>(code), info.code_size);
  patched[info.entry_offset] = char(0x0F);  // ud2
  patched[info.entry_offset + 1] = char(0x0B);
  const std::string blob = makeBlob(info.key, info.isa, patched, info.entry_offset, info.source_hash);
  BlobInfo reparsed;
  REQUIRE(parseBlob(reinterpret_cast<const uint8_t*>(blob.data()), blob.size(), 1u << 20, &reparsed, &code) ==
          BlobError::None);  // a well-formed blob: only running it shows the fault
  writeText(out + "/patched.bin", blob);
  const build::ProbeVerdict v = probe(out + "/patched.bin");
  INFO(v.reason);
  CHECK(v.outcome == ProbeOutcome::Crashed);
  CHECK(v.reason.find("SIGILL") != std::string::npos);
}

TEST_CASE("probe: a corrupted blob is refused by validation before anything runs") {
  const std::string out = scratchDir("probe-corrupt");
  writeText(out + "/junk.bin", std::string(200, 'x'));
  const build::ProbeVerdict v = probe(out + "/junk.bin");
  INFO(v.reason);
  CHECK(v.outcome == ProbeOutcome::Refused);
  CHECK(v.reason.find("junk.bin") != std::string::npos);
}

}  // namespace tileshade::test
