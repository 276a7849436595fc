// scene/atomic_file.cpp — "no partial output": temporary sibling + rename; size-capped file reads.
#include "scene/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <system_error>

namespace tileshade {

namespace fs = std::filesystem;

namespace {

std::atomic<unsigned long> g_temp_counter{0};

std::string tempPathFor(const std::string& path) {
  return path + ".tmp." + std::to_string(long(::getpid())) + "." +
         std::to_string(g_temp_counter.fetch_add(1));
}

void removeQuietly(const std::string& p) {
  std::error_code ec;
  fs::remove(p, ec);
}

}  // namespace

bool writeFileAtomically(const std::string& path,
                         const std::function<bool(const std::string& tmp_path, std::string* err)>& write,
                         std::string* err) {
  std::string local_err;
  std::string* e = err ? err : &local_err;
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
  const std::string tmp = tempPathFor(path);
  std::string write_err;
  bool ok = false;
  try {
    ok = write(tmp, &write_err);
  } catch (const std::exception& ex) {
    write_err = ex.what();
    ok = false;
  } catch (...) {
    write_err = "unknown exception while writing";
    ok = false;
  }
  if (!ok) {
    removeQuietly(tmp);
    if (write_err.empty()) write_err = "write failed";
    // Writers usually report "<tmp>: ..."; name the destination the user asked for instead.
    if (write_err.rfind(tmp, 0) == 0) write_err = write_err.substr(tmp.size());
    if (write_err.rfind(": ", 0) == 0) write_err = write_err.substr(2);
    *e = path + ": " + write_err;
    return false;
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    removeQuietly(tmp);
    *e = path + ": cannot rename temporary file into place: " + ec.message();
    return false;
  }
  return true;
}

bool writeBytesAtomically(const std::string& path, const std::string& bytes, std::string* err) {
  return writeFileAtomically(
      path,
      [&bytes](const std::string& tmp, std::string* werr) {
        std::FILE* f = std::fopen(tmp.c_str(), "wb");
        if (!f) {
          *werr = std::string("cannot create temporary file: ") + std::strerror(errno);
          return false;
        }
        const size_t n = bytes.empty() ? 0 : std::fwrite(bytes.data(), 1, bytes.size(), f);
        const int saved = errno;
        bool ok = n == bytes.size();
        if (!ok) *werr = std::string("write failed: ") + std::strerror(saved);
        if (std::fflush(f) != 0 && ok) {
          *werr = std::string("write failed: ") + std::strerror(errno);
          ok = false;
        }
        if (std::fclose(f) != 0 && ok) {
          *werr = std::string("close failed: ") + std::strerror(errno);
          ok = false;
        }
        return ok;
      },
      err);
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
