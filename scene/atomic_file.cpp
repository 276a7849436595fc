// scene/atomic_file.cpp — "no partial output": exclusive temporary siblings + rename, output
// transactions, size-capped file reads.
#include "scene/atomic_file.h"

#include <fcntl.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <stdexcept>
#include <filesystem>
#include <system_error>

namespace tileshade {

namespace fs = std::filesystem;

namespace {

/// 16 hex digits from the kernel's random source (getrandom), so a temporary name cannot be guessed.
std::string randomSuffix() {
  uint64_t v = 0;
  size_t got = 0;
  while (got < sizeof v) {
    const ssize_t n = ::getrandom(reinterpret_cast<char*>(&v) + got, sizeof v - got, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error(std::string("getrandom failed: ") + std::strerror(errno));
    got += size_t(n);
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

void removeQuietly(const std::string& p) {
  if (!p.empty()) ::unlink(p.c_str());
}

/// Creates the temporary, runs the writer on it and closes it. On failure nothing is left behind.
bool writeTemp(const std::string& path, const FileWriter& write, std::string* tmp_out, std::string* e) {
  if (!checkOutputDestination(path, e)) return false;
  std::string tmp;
  const int fd = createTempSibling(path, &tmp, e);
  if (fd < 0) return false;
  std::string write_err;
  bool ok = false;
  try {
    ok = write(fd, &write_err);
  } catch (const std::bad_alloc&) {
    write_err = "out of memory";
  } catch (const std::exception& ex) {
    write_err = ex.what();
  } catch (...) {
    write_err = "unknown exception while writing";
  }
  if (::close(fd) != 0 && ok) {
    write_err = std::string("close failed: ") + std::strerror(errno);
    ok = false;
  }
  if (!ok) {
    removeQuietly(tmp);
    if (write_err.empty()) write_err = "write failed";
    *e = path + ": " + write_err;
    return false;
  }
  *tmp_out = tmp;
  return true;
}

bool renameInto(const std::string& tmp, const std::string& path, std::string* e) {
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int saved = errno;
    removeQuietly(tmp);
    *e = path + ": cannot rename temporary file into place: " + std::strerror(saved);
    return false;
  }
  return true;
}

/// The absolute, symlink-resolved spelling of an output path (what two outputs must not share).
std::string outputIdentity(const std::string& path) {
  std::error_code ec;
  const fs::path abs = fs::absolute(path, ec);
  if (ec) return path;
  const fs::path canon = fs::weakly_canonical(abs, ec);
  return ec ? abs.lexically_normal().string() : canon.string();
}

}  // namespace

bool checkOutputDestination(const std::string& path, std::string* e) {
  if (path.empty()) {
    *e = "(empty path): cannot write an empty file name";
    return false;
  }
  std::error_code ec;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec)) {
    *e = path + ": cannot write: directory '" + dir.string() + "' does not exist";
    return false;
  }
  if (fs::is_directory(target, ec)) {
    *e = path + ": cannot write: it is a directory";
    return false;
  }
  return true;
}

bool checkDistinctOutputs(const std::vector<std::string>& paths, std::string* err) {
  for (size_t i = 0; i < paths.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (outputIdentity(paths[i]) == outputIdentity(paths[j])) {
        *err = paths[i] + ": names the same file as " + paths[j] + " (two outputs cannot share a file)";
        return false;
      }
  return true;
}

int createTempSibling(const std::string& path, std::string* tmp_path, std::string* err) {
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const std::string base = target.filename().string();
  for (int attempt = 0; attempt < 64; ++attempt) {
    const std::string tmp = (dir / ("." + base + ".tmp-" + randomSuffix())).string();
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd >= 0) {
      *tmp_path = tmp;
      return fd;
    }
    if (errno != EEXIST) {
      *err = path + ": cannot create temporary file: " + std::strerror(errno);
      return -1;
    }
  }
  *err = path + ": cannot create temporary file: every random name tried already exists";
  return -1;
}

bool createTempDirectory(const std::string& parent, const std::string& prefix, std::string* dir, std::string* err) {
  std::string templ = parent + "/" + prefix + "XXXXXX";
  if (::mkdtemp(templ.data()) == nullptr) {
    *err = parent + ": cannot create a temporary directory: " + std::strerror(errno);
    return false;
  }
  *dir = templ;
  return true;
}

bool writeAllToFd(int fd, const std::string& bytes, std::string* err) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      *err = std::string("write failed: ") + (n < 0 ? std::strerror(errno) : "no progress");
      return false;
    }
    done += size_t(n);
  }
  return true;
}

bool writeFileAtomically(const std::string& path, const FileWriter& write, std::string* err) {
  std::string local_err;
  std::string* e = err ? err : &local_err;
  std::string tmp;
  try {
    if (!writeTemp(path, write, &tmp, e)) return false;
  } catch (const std::exception& ex) {  // randomSuffix, filesystem queries
    *e = path + ": " + ex.what();
    return false;
  }
  return renameInto(tmp, path, e);
}

bool writeBytesAtomically(const std::string& path, const std::string& bytes, std::string* err) {
  return writeFileAtomically(
      path, [&bytes](int fd, std::string* werr) { return writeAllToFd(fd, bytes, werr); }, err);
}

OutputTransaction::~OutputTransaction() {
  if (!committed_)
    for (const Staged& s : staged_) removeQuietly(s.tmp);
}

bool OutputTransaction::stage(const std::string& path, const FileWriter& write, std::string* err) {
  std::string local_err;
  std::string* e = err ? err : &local_err;
  if (committed_) {
    *e = path + ": cannot stage an output after the others were committed";
    failed_ = true;
    return false;
  }
  const std::string id = outputIdentity(path);
  for (const Staged& s : staged_) {
    if (s.identity == id) {
      *e = path + ": names the same file as " + s.path + " (two outputs cannot share a file)";
      failed_ = true;
      return false;
    }
  }
  Staged s{path, "", id};
  try {
    if (!writeTemp(path, write, &s.tmp, e)) {
      failed_ = true;
      return false;
    }
  } catch (const std::exception& ex) {
    *e = path + ": " + ex.what();
    failed_ = true;
    return false;
  }
  staged_.push_back(std::move(s));
  return true;
}

bool OutputTransaction::stage(const std::string& path, const std::string& bytes, std::string* err) {
  return stage(path, [&bytes](int fd, std::string* werr) { return writeAllToFd(fd, bytes, werr); }, err);
}

bool OutputTransaction::commitAll(std::string* err) {
  std::string local_err;
  std::string* e = err ? err : &local_err;
  if (failed_) {
    *e = "an output failed; nothing was written";
    return false;
  }
  committed_ = true;
  for (size_t i = 0; i < staged_.size(); ++i) {
    if (!renameInto(staged_[i].tmp, staged_[i].path, e)) {
      for (size_t j = i + 1; j < staged_.size(); ++j) removeQuietly(staged_[j].tmp);
      return false;
    }
  }
  return true;
}

bool readFileBytes(const std::string& path, size_t max_bytes, std::string* out, std::string* err) {
  std::string local_err;
  std::string* e = err ? err : &local_err;
  // O_NONBLOCK so that opening a FIFO cannot hang; it is rejected below as not a regular file.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    *e = path + ": cannot open: " + std::strerror(errno);
    return false;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    *e = path + ": cannot stat: " + std::strerror(errno);
    ::close(fd);
    return false;
  }
  if (!S_ISREG(st.st_mode)) {
    *e = path + ": not a regular file";
    ::close(fd);
    return false;
  }
  if (uint64_t(st.st_size) > max_bytes) {
    *e = path + ": file too large (" + std::to_string(uint64_t(st.st_size)) + " bytes, limit " +
         std::to_string(max_bytes) + ")";
    ::close(fd);
    return false;
  }
  std::string data;
  try {
    data.resize(size_t(st.st_size));
  } catch (const std::exception&) {
    *e = path + ": out of memory reading file";
    ::close(fd);
    return false;
  }
  size_t got = 0;
  while (got < data.size()) {
    const ssize_t r = ::read(fd, data.data() + got, data.size() - got);
    if (r < 0) {
      if (errno == EINTR) continue;
      *e = path + ": read failed: " + std::strerror(errno);
      ::close(fd);
      return false;
    }
    if (r == 0) break;  // the file shrank while we read it
    got += size_t(r);
  }
  // The file may also have grown since fstat: refuse rather than read past the cap.
  char extra = 0;
  if (got == data.size() && ::read(fd, &extra, 1) > 0) {
    *e = path + ": file changed size while being read";
    ::close(fd);
    return false;
  }
  ::close(fd);
  data.resize(got);
  *out = std::move(data);
  return true;
}

}  // namespace tileshade
