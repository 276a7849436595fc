// build_tools/direct_hash.cpp — direct-mode manifests: <cache>/direct/<inputs hash>.
#include "build_tools/direct_hash.h"

#include <sys/stat.h>

#include <filesystem>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "build_tools/build_record.h"
#include "master_shader/kernel_abi.h"
#include "permutations/blob_format.h"
#include "permutations/content_hash.h"
#include "scene/atomic_file.h"

namespace tileshade::build {

namespace {

constexpr const char* kMagic = "tileshade-direct 1";

bool manifestPath(const Toolchain& tc, const BlobCompileRequest& req, const std::string& cache_dir,
                  std::string* path) {
  std::string identity, err;
  if (cache_dir.empty() || !toolchainIdentity(tc, cache_dir, &identity, &err)) return false;
  ContentHash h;
  h.add(kMagic).add(uint64_t(kBlobRecipeVersion)).add(req.source).add(identity);
  for (const std::string& a : kernelCompileArgs(req.key, req.isa, req.include_dir)) h.add(a);
  h.add(uint64_t(TS_KERNEL_ABI_VERSION)).add(uint64_t(kernelAbiLayout())).add(featureTableHash());
  h.add(flatImageLinkerScript());
  *path = cache_dir + "/direct/" + h.hex();
  return true;
}

/// The content hash of a file, memoised in the process by its identity and change times: the
/// keys of one build list the same dozen files, each hashed once per build instead of per key.
bool fileHash(const std::string& path, std::string* hex) {
  struct stat st {};
  std::string stamp;
  if (stat(path.c_str(), &st) == 0)
    stamp = path + '\n' + std::to_string(st.st_dev) + ' ' + std::to_string(st.st_ino) + ' ' + std::to_string(st.st_size) +
            ' ' + std::to_string(st.st_mtim.tv_sec) + '.' + std::to_string(st.st_mtim.tv_nsec) + ' ' +
            std::to_string(st.st_ctim.tv_sec) + '.' + std::to_string(st.st_ctim.tv_nsec);
  static std::mutex mutex;
  static std::unordered_map<std::string, std::string> known;
  if (!stamp.empty()) {
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = known.find(stamp);
    if (it != known.end()) return *hex = it->second, true;
  }
  std::string bytes, err;
  if (!readFileBytes(path, 64u << 20, &bytes, &err)) return false;
  *hex = hex16(fnv1a64(bytes.data(), bytes.size()));
  if (!stamp.empty()) {
    std::lock_guard<std::mutex> lock(mutex);
    known[stamp] = *hex;
  }
  return true;
}

/// The prerequisites of a make-style depfile ("target: a b \\\n c").
std::vector<std::string> depfilePaths(const std::string& text) {
  std::vector<std::string> paths;
  const size_t colon = text.find(": ");
  std::string cur;
  for (size_t i = colon == std::string::npos ? text.size() : colon + 2; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\\' && i + 1 < text.size() && text[i + 1] == ' ') {
      cur += ' ';
      ++i;
    } else if (c == '\\' && i + 1 < text.size() && text[i + 1] == '\n') {
      ++i;
    } else if (c == ' ' || c == '\n' || c == '\t' || c == '\r') {
      if (!cur.empty()) paths.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) paths.push_back(cur);
  return paths;
}

std::string depEscape(const std::string& p) {
  std::string o;
  for (char c : p) o += c == ' ' ? std::string("\\ ") : std::string(1, c);
  return o;
}

}  // namespace

bool directLookup(const Toolchain& tc, const BlobCompileRequest& req, const std::string& cache_dir,
                  const std::string& depfile, const std::string& depfile_target, uint64_t* source_hash) {
  std::string path, text, err;
  if (!manifestPath(tc, req, cache_dir, &path) || !readFileBytes(path, 1 << 20, &text, &err)) return false;
  std::vector<std::string> lines;
  for (size_t start = 0; start < text.size();) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  if (lines.size() < 3 || lines[0] != kMagic || lines[1].rfind("source_hash ", 0) != 0) return false;
  std::string deps = depEscape(depfile_target) + ":";
  for (size_t i = 2; i < lines.size(); ++i) {
    if (lines[i].size() < 18) return false;
    std::string hex;
    const std::string file = lines[i].substr(17);
    if (!fileHash(file, &hex) || hex != lines[i].substr(0, 16)) return false;
    deps += " \\\n  " + depEscape(file);
  }
  try {
    *source_hash = std::stoull(lines[1].substr(12), nullptr, 16);
  } catch (...) {
    return false;
  }
  // Unchanged (a no-op build): left alone, as ninja's restat expects.
  std::string current;
  if (readFileBytes(depfile, 1 << 20, &current, &err) && current == deps + "\n") return true;
  return writeBytesAtomically(depfile, deps + "\n", &err);
}

void directStore(const Toolchain& tc, const BlobCompileRequest& req, const std::string& cache_dir,
                 const std::string& depfile, uint64_t source_hash) {
  std::string path, deps, err;
  if (!manifestPath(tc, req, cache_dir, &path) || !readFileBytes(depfile, 1 << 20, &deps, &err)) return;
  std::string text = std::string(kMagic) + "\nsource_hash " + hex16(source_hash) + "\n";
  for (const std::string& file : depfilePaths(deps)) {
    std::string hex;
    if (!fileHash(file, &hex)) return;
    text += hex + " " + file + "\n";
  }
  std::error_code ec;
  std::filesystem::create_directories(cache_dir + "/direct", ec);
  writeBytesAtomically(path, text, &err);
}

}  // namespace tileshade::build
