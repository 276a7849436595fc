// tests/test_compile_server.cpp — the `server` compile path: the same bytes as the in-process
// path, and a child that crashes, hangs or never starts is reported with how it ended, reaped,
// and replaced by a fresh one on the next start.
#include <catch2/catch.hpp>

#include <signal.h>

#include <cstring>
#include <filesystem>

#include "build_tools/build_one.h"
#include "build_tools/compile_server.h"
#include "build_tools/inprocess_compiler.h"
#include "build_tools/process.h"
#include "tests/build_test_helpers.h"

namespace tileshade::test {
namespace {

namespace fs = std::filesystem;

build::BuildOneResult buildBy(build::CompilePath path, const std::string& out, PermutationKey key) {
  build::BlobCompileRequest req = blobRequest(TILESHADE_SOURCE_DIR, out, key, KernelIsa::Avx2);
  req.compile_path = path;
  return build::buildOne(req, "");
}

/// The frame a real server sends first ("ready", the libraries' versions), made here from the
/// module's own answer, so that a scripted child passes the version check like the real one.
std::string helloFrame() {
  std::string clang, lld, err;
  REQUIRE(build::inprocessLibraryVersions(&clang, &lld, &err));
  std::string f;
  const uint32_t n = 3;
  f.append(reinterpret_cast<const char*>(&n), sizeof n);
  for (const std::string& s : {std::string("ready"), clang, lld}) {
    const uint64_t len = s.size();
    f.append(reinterpret_cast<const char*>(&len), sizeof len);
    f += s;
  }
  return f;
}

/// A scripted child: says hello like a server, then runs `then` (sh) once a request arrives.
std::vector<std::string> scriptedServer(const std::string& dir, const std::string& then) {
  writeText(dir + "/hello", helloFrame());
  return {"/bin/sh", "-c", "cat '" + dir + "/hello' >&3; head -c 1 <&3 >/dev/null; " + then};
}

build::Toolchain toolchain() {
  build::Toolchain tc;
  std::string err;
  REQUIRE(build::findToolchain(&tc, &err));
  return tc;
}

bool processAlive(int pid) { return pid > 0 && kill(pid, 0) == 0; }

}  // namespace

TEST_CASE("the server path builds blobs byte-identical to the in-process path") {
  PermutationKey spot = smallKey();
  spot.set(Feature::LightSpot);
  const std::string server_out = scratchDir("server-path"), inproc_out = scratchDir("server-inproc");
  for (PermutationKey key : {smallKey(), canonicalize(spot)}) {
    const build::BuildOneResult s = buildBy(build::CompilePath::Server, server_out, key);
    const build::BuildOneResult l = buildBy(build::CompilePath::InProcess, inproc_out, key);
    INFO(keyToNames(key) << ": " << s.error << s.compile.diagnostics << l.error);
    REQUIRE(s.ok());
    REQUIRE(l.ok());
    const std::string stem = blobStem(key, KernelIsa::Avx2);
    const std::string bin = readText(inproc_out + "/" + stem + ".bin");
    REQUIRE(bin.size() > 64);
    CHECK(readText(server_out + "/" + stem + ".bin") == bin);
    CHECK(s.record.cache_address == l.record.cache_address);  // the same libraries produced both
  }
  CHECK(build::threadCompileServer().running());
  CHECK(build::threadCompileServer().starts() == 1);  // one child served every blob of this thread
}

TEST_CASE("a compiler error on the server path is the tool's diagnostics and the server keeps running") {
  const std::string root = shaderCopy("server-syntax");
  appendText(root + "/master_shader/master_shader.c", "\nint broken_here = ;\n");
  build::BlobCompileRequest req = blobRequest(root, root + "/out", smallKey(), KernelIsa::Avx2);
  req.compile_path = build::CompilePath::Server;
  const build::BuildOneResult r = build::buildOne(req, "");
  REQUIRE_FALSE(r.ok());
  CHECK(r.compile.diagnostics.find("master_shader.c:") != std::string::npos);
  CHECK(r.compile.diagnostics.find("error:") != std::string::npos);
  CHECK(build::threadCompileServer().running());
}

TEST_CASE("a compile server that dies of a signal during a call is reported with the signal and reaped") {
  const std::string dir = scratchDir("server-segv");
  build::CompileServer server(scriptedServer(dir, "echo 'clang: internal error in the backend' >&2; kill -SEGV $$"));
  std::string err, out, diag;
  REQUIRE(server.start(toolchain(), "", &err));
  const int pid = server.pid();
  CHECK_FALSE(server.call(build::CompileServerOp::Compile, {"clang", "-c", "k.c"}, &out, &diag, &err));
  CHECK(err.find("SIGSEGV") != std::string::npos);
  CHECK(err.find("compile of k.c") != std::string::npos);
  CHECK(err.find("internal error in the backend") != std::string::npos);  // its stderr, for the reason
  CHECK_FALSE(server.running());
  CHECK_FALSE(processAlive(pid));  // reaped: no zombie either
}

TEST_CASE("a compile server that hangs past the call's limit is killed and reported as such") {
  const std::string dir = scratchDir("server-hang");
  build::CompileServer server(scriptedServer(dir, "sleep 60"));
  std::string err, out, diag;
  REQUIRE(server.start(toolchain(), "", &err));
  const int pid = server.pid();
  const auto t0 = std::chrono::steady_clock::now();
  CHECK_FALSE(server.call(build::CompileServerOp::Preprocess, {"clang", "-E", "k.c"}, &out, &diag, &err, 0.5));
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30));
  CHECK(err.find("did not finish within") != std::string::npos);
  CHECK_FALSE(server.running());
  CHECK_FALSE(processAlive(pid));
}

TEST_CASE("after a crashed compile server the next start runs a fresh one that compiles") {
  const std::string dir = scratchDir("server-restart");
  // The first child crashes on its first request; the next is the real server.
  writeText(dir + "/hello", helloFrame());
  const std::string script = "if [ -e '" + dir + "/crashed' ]; then exec '" + TILESHADE_BUILD_TOOL +
                             "' compile-server; fi; touch '" + dir + "/crashed'; cat '" + dir +
                             "/hello' >&3; head -c 1 <&3 >/dev/null; kill -ILL $$";
  build::CompileServer server({"/bin/sh", "-c", script});
  const build::Toolchain tc = toolchain();
  std::string err, out, diag;
  REQUIRE(server.start(tc, "", &err));
  const std::string source = dir + "/t.c";
  writeText(source, "int twice(int x) { return 2 * x; }\n");
  const std::vector<std::string> pp = {tc.clang, "-E", "-P", source, "-o", "-"};
  CHECK_FALSE(server.call(build::CompileServerOp::Preprocess, pp, &out, &diag, &err));
  CHECK(err.find("SIGILL") != std::string::npos);
  REQUIRE(server.start(tc, "", &err));
  CHECK(server.starts() == 2);
  CHECK(server.call(build::CompileServerOp::Preprocess, pp, &out, &diag, &err));
  CHECK(err.empty());
  CHECK(out.find("int twice(int x)") != std::string::npos);
}

TEST_CASE("a compile server command that cannot run is a start error naming how it ended") {
  build::CompileServer server({"/bin/sh", "-c", "echo 'no such module' >&2; exit 7"});
  std::string err;
  CHECK_FALSE(server.start(toolchain(), "", &err));
  CHECK(err.find("exited with status 7") != std::string::npos);
  CHECK(err.find("no such module") != std::string::npos);
  CHECK_FALSE(server.running());
}

TEST_CASE("the build tool beside an executable is used only when no one else can write it") {
  const std::string dir = scratchDir("build-tool-beside");
  const std::string self = dir + "/bin/tileshade", tool = dir + "/bin/tileshade-build";
  fs::create_directories(dir + "/bin");
  writeText(self, "#!/bin/sh\n");
  fs::copy_file("/bin/true", tool, fs::copy_options::overwrite_existing);
  fs::permissions(tool, fs::perms(0755));
  CHECK(build::buildToolExecutableBeside(self) == tool);
  fs::permissions(tool, fs::perms(0775));  // group-writable: anyone in the group could plant code
  CHECK(build::buildToolExecutableBeside(self) == self);
  fs::permissions(tool, fs::perms(0757));
  CHECK(build::buildToolExecutableBeside(self) == self);
  fs::permissions(tool, fs::perms(0755));
  CHECK(build::buildToolExecutableBeside(self) == tool);
  // The build tree's layout: <tree>/cli/tileshade and <tree>/build_tools/tileshade-build.
  fs::create_directories(dir + "/tree/cli");
  fs::create_directories(dir + "/tree/build_tools");
  fs::copy_file("/bin/true", dir + "/tree/build_tools/tileshade-build");
  fs::permissions(dir + "/tree/build_tools/tileshade-build", fs::perms(0755));
  CHECK(build::buildToolExecutableBeside(dir + "/tree/cli/tileshade") == dir + "/tree/cli/../build_tools/tileshade-build");
}

TEST_CASE("compile-server run by hand without its socket says how it is started") {
  const build::ProcessResult r = build::runProcess({TILESHADE_BUILD_TOOL, "compile-server"});
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("file descriptor 3 is not open") != std::string::npos);
}

}  // namespace tileshade::test
