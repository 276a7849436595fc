// build_tools/blob_compiler.cpp — clang-19 -> verify object -> ld.lld-19 flat image -> verify
// image -> flat bytes (as llvm-objcopy -O binary) -> makeBlob; plus the "built from" hash. The
// tools run as processes (driver path) or in this process (build_tools/inprocess_compiler.h)
// with the same command lines.
#include "build_tools/blob_compiler.h"

#include <string.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <mutex>

#include "build_tools/blob_object.h"
#include "build_tools/build_record.h"
#include "build_tools/compile_server.h"
#include "build_tools/process.h"
#include "master_shader/kernel_abi.h"
#include "permutations/blob_format.h"
#include "permutations/content_hash.h"
#include "permutations/local_store_plan.h"
#include "scene/atomic_file.h"

namespace tileshade::build {

namespace fs = std::filesystem;

const char* blobStageName(BlobStage s) {
  switch (s) {
    case BlobStage::None: return "ok";
    case BlobStage::Setup: return "setup";
    case BlobStage::Preprocess: return "preprocess";
    case BlobStage::Compile: return "compile";
    case BlobStage::Verify: return "verify";
    case BlobStage::Link: return "link";
    case BlobStage::Extract: return "extract";
    case BlobStage::Write: return "write";
  }
  return "?";
}

namespace {

std::string describe(const BlobCompileRequest& req) {
  return "key " + keyToId(req.key) + " (" + keyToNames(req.key) + ") for " + isaName(req.isa);
}

bool fail(BlobCompileResult* r, const BlobCompileRequest& req, BlobStage stage, const std::string& what,
          const std::string& diagnostics = "") {
  r->failed_stage = stage;
  r->error = describe(req) + ": " + what;
  r->diagnostics = diagnostics;
  return false;
}

std::string readAll(const std::string& path, std::string* err) {
  std::string bytes;
  if (!readFileBytes(path, 64u << 20, &bytes, err)) return "";
  return bytes;
}

/// A command line for the in-process driver: argv[0] the real clang binary (/usr/lib/llvm-19/bin/
/// clang), from whose directory the driver finds its resource headers as the binary itself does.
std::vector<std::string> inprocessCommand(std::vector<std::string> cmd) {
  std::error_code ec;
  const fs::path real = fs::canonical(findExecutable(cmd[0]), ec);
  if (!ec) cmd[0] = real.string();
  return cmd;
}

/// Readies a library path: the module loaded and checked (inprocess), or this thread's compile
/// server running and checked (server). Nothing to do for the driver.
bool readyCompilePath(const Toolchain& tc, const BlobCompileRequest& req, CompilePath path, std::string* err) {
  if (path == CompilePath::InProcess) return loadInprocessCompiler(tc, req.cache_dir, err);
  if (path == CompilePath::Server) return threadCompileServer().start(tc, req.cache_dir, err);
  return true;
}

/// One tool command line through a library path. False with *err empty: the tool failed (its
/// text in *diagnostics); with *err set: the compile server died or hung (the key is refused,
/// the next request gets a new server), or this call's in-process compile crashed (recovered).
/// Once any in-process compile of this process crashed, every call goes to this thread's compile
/// server instead (started here if need be): the libraries' state in this process is unknown.
bool runLibraryTool(const Toolchain& tc, const BlobCompileRequest& req, CompilePath path, CompileServerOp op,
                    const std::vector<std::string>& cmd, std::string* output, std::string* diagnostics,
                    std::string* err) {
  err->clear();
  const std::vector<std::string> argv = op == CompileServerOp::Link ? cmd : inprocessCommand(cmd);
  if (path == CompilePath::InProcess && inprocessCrashSignal() != 0) {
    if (!threadCompileServer().running() && !threadCompileServer().start(tc, req.cache_dir, err)) return false;
    path = CompilePath::Server;
  }
  if (path == CompilePath::Server) return threadCompileServer().call(op, argv, output, diagnostics, err);
  bool ok = false;
  switch (op) {
    case CompileServerOp::Preprocess: ok = inprocessPreprocess(argv, output, diagnostics); break;
    case CompileServerOp::Compile: ok = inprocessCompile(argv, output, diagnostics); break;
    case CompileServerOp::Link: ok = inprocessLink(argv, diagnostics); break;
  }
  if (const int sig = op == CompileServerOp::Link ? 0 : inprocessLastCallCrash(); !ok && sig != 0)
    *err = (sig > 0 ? "clang crashed in this process (signal " + std::to_string(sig) + ", " + strsignal(sig) + ")"
                    : std::string("clang stopped on a fatal error in this process")) +
           "; this process's later compiles run in compile-server children";
  return ok;
}

bool printedAutoNote = false;
std::mutex autoNoteMutex;

}  // namespace

bool resolveCompilePath(const BlobCompileRequest& req, CompilePath* path, std::string* err) {
  if (!req.launcher.empty() || req.compile_path == CompilePath::Driver) return *path = CompilePath::Driver, true;
  std::string why = "no in-process compiler module";
  if (!inprocessModulePath().empty()) {
    // (After a compiler crash recovered in this process, runLibraryTool sends every call of an
    // in-process path to a compile-server child, whichever blob or thread it comes from.)
    return *path = req.compile_path == CompilePath::Server ? CompilePath::Server : CompilePath::InProcess, true;
  }
  if (req.compile_path == CompilePath::InProcess || req.compile_path == CompilePath::Server) {
    *err = why;
    return false;
  }
  std::lock_guard<std::mutex> lock(autoNoteMutex);
  if (!printedAutoNote) std::cerr << "note: compiling through clang-19 and ld.lld-19 processes: " << why << "\n";
  printedAutoNote = true;
  *path = CompilePath::Driver;
  return true;
}

bool compileProducer(const BlobCompileRequest& req, std::string* producer, std::string* err) {
  CompilePath path;
  if (!resolveCompilePath(req, &path, err)) return false;
  if (path == CompilePath::Driver) return producer->clear(), true;
  return inprocessProducer(producer, err);
}

std::vector<std::string> blobCompileCommand(const Toolchain& tc, const BlobCompileRequest& req,
                                            const std::string& object, const std::string& depfile) {
  std::vector<std::string> cmd = req.launcher;
  cmd.push_back(tc.clang);
  for (const std::string& a : kernelCompileArgs(req.key, req.isa, req.include_dir)) cmd.push_back(a);
  for (const char* a : {"-MD", "-MF"}) cmd.push_back(a);
  cmd.push_back(depfile);
  cmd.push_back("-c");
  cmd.push_back(req.source);
  cmd.push_back("-o");
  cmd.push_back(object);
  return cmd;
}

bool computeSourceHash(const Toolchain& tc, const BlobCompileRequest& req, const std::string& depfile,
                       const std::string& depfile_target, uint64_t* hash, BlobCompileResult* result) {
  std::string identity, err;
  if (!toolchainIdentity(tc, req.cache_dir, &identity, &err))
    return fail(result, req, BlobStage::Setup, err);
  std::vector<std::string> cmd = {tc.clang};
  const std::vector<std::string> args = kernelCompileArgs(req.key, req.isa, req.include_dir);
  cmd.insert(cmd.end(), args.begin(), args.end());
  for (const std::string& a : {std::string("-E"), std::string("-P"), std::string("-MD"), std::string("-MF"),
                               depfile, std::string("-MT"), depfile_target, req.source, std::string("-o"),
                               std::string("-")})
    cmd.push_back(a);
  CompilePath path;
  if (!resolveCompilePath(req, &path, &err) || !readyCompilePath(tc, req, path, &err))
    return fail(result, req, BlobStage::Setup, err);
  std::string text;
  if (path != CompilePath::Driver) {
    std::string diagnostics;
    if (!runLibraryTool(tc, req, path, CompileServerOp::Preprocess, cmd, &text, &diagnostics, &err))
      return fail(result, req, BlobStage::Preprocess, err.empty() ? "preprocessing failed" : err, diagnostics);
  } else {
    const ProcessResult pp = runProcess(cmd);
    if (pp.exit_code != 0)
      return fail(result, req, BlobStage::Preprocess, pp.started() ? "preprocessing failed" : pp.err, pp.err);
    text = pp.out;
  }
  ContentHash h;
  h.add("tileshade blob").add(uint64_t(kBlobRecipeVersion)).add(uint64_t(kBlobFormatVersion));
  h.add(text);
  for (const std::string& d : keyToDefines(req.key)) h.add(d);
  h.add(identity);
  for (const std::string& f : kernelFlags()) h.add(f);
  h.add(std::string("-march=") + isaMarch(req.isa)).add(kBlobEntrySymbol);
  h.add(uint64_t(TS_KERNEL_ABI_VERSION)).add(uint64_t(kernelAbiLayout())).add(featureTableHash());
  h.add(flatImageLinkerScript());
  *hash = h.value();
  return true;
}

uint64_t cacheAddress(uint64_t source_hash, const std::vector<std::string>& launcher, const std::string& producer) {
  if (launcher.empty() && producer.empty()) return source_hash;
  ContentHash h;
  h.add("tileshade cache address").add(source_hash).add(uint64_t(launcher.size()));
  for (const std::string& w : launcher) h.add(w);
  if (!producer.empty()) h.add("producer").add(producer);
  return h.value();
}

namespace {

/// The private work directory of one compile (req.keep_dir when set): created exclusively with an
/// unpredictable name (mkdtemp), so nothing planted beforehand can receive the compiler's outputs.
bool makeWorkDirectory(const BlobCompileRequest& req, std::string* tmp, BlobCompileResult* r) {
  std::error_code ec;
  *tmp = req.keep_dir;
  if (!tmp->empty()) {
    fs::create_directories(*tmp, ec);
    return !ec || fail(r, req, BlobStage::Setup, "cannot create " + *tmp + ": " + ec.message());
  }
  std::string mkerr;
  fs::create_directories(req.out_dir + "/.tmp", ec);
  if (ec || !createTempDirectory(req.out_dir + "/.tmp", req.stem() + ".", tmp, &mkerr))
    return fail(r, req, BlobStage::Setup, ec ? "cannot create " + req.out_dir + "/.tmp: " + ec.message() : mkerr);
  return true;
}

/// Compiles the object into *bytes (and the file `obj`): in memory through clang's libraries
/// (lld reads its inputs from files, so it is written once), or by a clang-19 process.
bool compileObject(const Toolchain& tc, const BlobCompileRequest& req, CompilePath path, const std::string& tmp,
                   const std::string& obj, std::string* bytes, BlobCompileResult* r) {
  const std::vector<std::string> compile = blobCompileCommand(tc, req, obj, tmp + "/" + req.stem() + ".obj.d");
  std::string err;
  if (path != CompilePath::Driver) {
    std::string diagnostics;
    if (!runLibraryTool(tc, req, path, CompileServerOp::Compile, compile, bytes, &diagnostics, &err))
      return fail(r, req, BlobStage::Compile, err.empty() ? "compilation failed" : err, diagnostics);
    if (!writeBytesAtomically(obj, *bytes, &err)) return fail(r, req, BlobStage::Setup, err);
  } else {
    const ProcessResult cc = runProcess(compile);
    if (cc.exit_code != 0)
      return fail(r, req, BlobStage::Compile, cc.started() ? "compilation failed" : cc.err, cc.out + cc.err);
    *bytes = readAll(obj, &err);
  }
  return !bytes->empty() || fail(r, req, BlobStage::Compile, "no object: " + err);
}

/// Who compiled it: through a launcher (distcc) the object may come from another machine, whose
/// compiler must be this one, or the blob would not match the übershader linked into the host.
bool checkObjectCompiler(const Toolchain& tc, const BlobCompileRequest& req, const std::string& bytes,
                         BlobCompileResult* r) {
  std::string identity, producer, err;
  if (!toolIdentity(tc.clang, req.cache_dir, &identity, &err)) return fail(r, req, BlobStage::Setup, err);
  const std::string local = compilerProducerLine(identity);
  if (!readObjectProducer(bytes, &producer) || producer.find(local) == std::string::npos)
    return fail(r, req, BlobStage::Verify,
                "the object was compiled by '" + (producer.empty() ? std::string("an unknown compiler") : producer) +
                    "', not by this machine's '" + local + "' (a distcc host with another compiler?)");
  return true;
}

/// Links `obj` into the flat image `elf` by the linker script `script`: lld's library, or ld.lld-19.
bool linkFlatImage(const Toolchain& tc, const BlobCompileRequest& req, CompilePath path, const std::string& script,
                   const std::string& obj, const std::string& elf, BlobCompileResult* r) {
  std::string err;
  if (!writeBytesAtomically(script, flatImageLinkerScript(), &err)) return fail(r, req, BlobStage::Setup, err);
  // --no-mmap-output-file: lld writes the image from memory instead of an mmap'ed temporary file
  // (fewer files to remove on a signal on the in-process path); the bytes are the same.
  const std::vector<std::string> link = {tc.lld, "-pie", "--no-dynamic-linker", "--build-id=none", "-z", "norelro",
                                         "--threads=1", "--no-mmap-output-file", "-T", script, obj, "-o", elf};
  std::string link_output;
  bool linked;
  if (path != CompilePath::Driver) {
    std::string unused;
    linked = runLibraryTool(tc, req, path, CompileServerOp::Link, link, &unused, &link_output, &err);
    if (!linked && !err.empty()) return fail(r, req, BlobStage::Link, err, link_output);
  } else {
    const ProcessResult ld = runProcess(link);
    linked = ld.exit_code == 0;
    link_output = ld.out + ld.err;
  }
  return linked || fail(r, req, BlobStage::Link, "linking the flat image failed", link_output);
}

/// The linked image verified, its flat code extracted and wrapped as a blob, parsed back.
void finishBlob(const BlobCompileRequest& req, const std::string& elf, uint64_t source_hash, BlobCompileResult* r) {
  std::string err;
  const std::string bytes = readAll(elf, &err);
  const uint64_t max_size = req.max_image_size ? req.max_image_size : defaultOverlayBytes();
  const VerifyReport v = verifyKernelImage(bytes, kBlobEntrySymbol, max_size);
  if (!v.ok()) {
    r->verify_failure = v.failure;
    fail(r, req, BlobStage::Verify, "refused (" + std::string(verifyFailureName(v.failure)) + "): " + v.reason);
    return;
  }
  std::string code;
  if (!extractFlatImage(bytes, &code, &err) || code.size() != v.image_size) {
    fail(r, req, BlobStage::Extract,
         !err.empty() ? err
                      : "flat image of " + std::to_string(code.size()) + " bytes, expected " +
                            std::to_string(v.image_size));
    return;
  }
  r->blob = makeBlob(req.key, req.isa, code, uint32_t(v.entry_offset), source_hash);
  const uint8_t* parsed_code = nullptr;
  const BlobError be = parseBlob(reinterpret_cast<const uint8_t*>(r->blob.data()), r->blob.size(),
                                 uint32_t(max_size), &r->info, &parsed_code);
  if (be != BlobError::None) fail(r, req, BlobStage::Extract, std::string("blob refused: ") + blobErrorText(be));
}

}  // namespace

BlobCompileResult compileBlob(const Toolchain& tc, const BlobCompileRequest& req, uint64_t source_hash) {
  const auto t0 = std::chrono::steady_clock::now();
  BlobCompileResult r;
  const std::string stem = req.stem();
  std::string tmp;
  if (!makeWorkDirectory(req, &tmp, &r)) return r;
  struct Cleanup {
    std::string dir;
    ~Cleanup() {
      std::error_code e;
      if (!dir.empty()) fs::remove_all(dir, e);
    }
  } cleanup{req.keep_dir.empty() ? tmp : ""};

  const std::string obj = tmp + "/" + stem + ".obj", elf = tmp + "/" + stem + ".elf",
                    script = tmp + "/" + stem + ".ld";
  std::string err;
  CompilePath path;
  if (!resolveCompilePath(req, &path, &err) || !readyCompilePath(tc, req, path, &err)) {
    fail(&r, req, BlobStage::Setup, err);
    return r;
  }
  std::string bytes;
  if (!compileObject(tc, req, path, tmp, obj, &bytes, &r) || !checkObjectCompiler(tc, req, bytes, &r)) return r;
  const VerifyReport v = verifyKernelObject(bytes, kBlobEntrySymbol);
  if (!v.ok()) {
    r.verify_failure = v.failure;
    fail(&r, req, BlobStage::Verify, "refused (" + std::string(verifyFailureName(v.failure)) + "): " + v.reason);
    return r;
  }
  if (!linkFlatImage(tc, req, path, script, obj, elf, &r)) return r;
  finishBlob(req, elf, source_hash, &r);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

bool writeBlobOutputs(const std::string& dir, const std::string& stem, const std::string& blob,
                      const BlobInfo& info, std::string* err) {
  const std::string symbol = blobSymbol(stem);
  const std::string comment =
      "/* generated by tileshade build — permutation blob " + stem + " (do not edit)\n" +
      " * key " + keyToId(info.key) + ": " + keyToNames(info.key) + "\n" + " * isa " + isaName(info.isa) +
      " (-march=" + isaMarch(info.isa) + "), code " + std::to_string(info.code_size) + " bytes, entry +" +
      std::to_string(info.entry_offset) + "\n" + " * source_hash " + hex16(info.source_hash) + ", code_checksum " + hex16(info.code_checksum) +
      "\n */\n";
  return writeBytesAtomically(dir + "/" + stem + ".bin", blob, err) &&
         writeBytesAtomically(dir + "/" + stem + ".h", makeBlobHeader(symbol, blob, comment), err) &&
         writeBytesAtomically(dir + "/" + stem + ".o", makeBlobObject(symbol, blob), err);
}

}  // namespace tileshade::build
