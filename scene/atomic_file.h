// scene/atomic_file.h — "no partial output": exclusive temporary siblings renamed on success.
#pragma once
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace tileshade {

/// Writes a file's bytes to an open descriptor (a freshly created, empty temporary file). Returns
/// false with *err on failure; must not close fd.
using FileWriter = std::function<bool(int fd, std::string* err)>;

/// Creates a new temporary file in the directory of `path`, with an unpredictable name
/// (".<name>.tmp-<16 random hex digits>") opened O_CREAT|O_EXCL|O_NOFOLLOW, so nothing planted at
/// any name (a symlink, a file) is ever opened or followed. *tmp_path gets its name.
/// Returns the descriptor, or -1 with *err = "<path>: <problem>".
int createTempSibling(const std::string& path, std::string* tmp_path, std::string* err);

/// Creates a new directory "<parent>/<prefix>XXXXXX" (mkdtemp: unpredictable name, mode 0700,
/// never an existing entry). *dir gets its path; false with *err on failure.
bool createTempDirectory(const std::string& parent, const std::string& prefix, std::string* dir, std::string* err);

/// Calls write(fd) on an exclusive temporary sibling of `path` (createTempSibling). If it returns
/// true the temporary is renamed over `path`; otherwise (or on exception) it is removed and false
/// is returned. *err gets "<path>: <problem>" on failure.
bool writeFileAtomically(const std::string& path, const FileWriter& write, std::string* err);

/// Writes a whole text/binary buffer atomically.
bool writeBytesAtomically(const std::string& path, const std::string& bytes, std::string* err);

/// Writes all of `bytes` to fd (retrying short writes); false with *err on failure.
bool writeAllToFd(int fd, const std::string& bytes, std::string* err);

/// False with *err = "<path>: cannot write: directory 'D' does not exist" (or "...: it is a
/// directory", or an empty name) when no file can be written at `path`: commands check their
/// outputs with it before the work that makes them, so a typo costs no render.
bool checkOutputDestination(const std::string& path, std::string* err);

/// False with *err = "<b>: names the same file as <a>" when two paths name one file (compared as
/// absolute paths with symlinks resolved).
bool checkDistinctOutputs(const std::vector<std::string>& paths, std::string* err);

/// Several outputs written as one: stage() writes each into its own temporary sibling; commitAll()
/// renames them all into place only after every one was written. Nothing is renamed if any stage
/// failed; the destructor removes every temporary not committed. Two stages naming the same file
/// (by absolute, symlink-resolved path) are refused.
class OutputTransaction {
 public:
  OutputTransaction() = default;
  OutputTransaction(const OutputTransaction&) = delete;
  OutputTransaction& operator=(const OutputTransaction&) = delete;
  ~OutputTransaction();

  bool stage(const std::string& path, const FileWriter& write, std::string* err);
  bool stage(const std::string& path, const std::string& bytes, std::string* err);
  /// Renames every staged temporary over its destination, in staging order. False if a stage
  /// failed earlier (then nothing is renamed) or a rename fails (*err names it; the outputs staged
  /// after it are not renamed).
  bool commitAll(std::string* err);
  size_t size() const { return staged_.size(); }

 private:
  struct Staged {
    std::string path, tmp, identity;
  };
  std::vector<Staged> staged_;
  bool failed_ = false;
  bool committed_ = false;
};

/// Reads a whole file, refusing files larger than max_bytes.
bool readFileBytes(const std::string& path, size_t max_bytes, std::string* out, std::string* err);

}  // namespace tileshade
