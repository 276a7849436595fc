// permutations/trusted_files.cpp — owner and mode checks on directories, their ancestors and open files.
#include "permutations/trusted_files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace tileshade {

namespace {

std::string octal(mode_t m) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%04o", unsigned(m & 07777));
  return buf;
}

std::string advice(const TrustSubject& s) {
  return std::string(" (a ") + s.what + " holds native code: trust it as you would a shared library" +
         (s.override ? std::string("; pass ") + s.override + " to accept it anyway" : std::string()) + ")";
}

/// Owner and mode of one path element; `ancestor` allows the sticky bit.
bool checkStat(const std::string& path, const struct stat& st, bool ancestor, const TrustSubject& s,
               std::string* err) {
  const uid_t me = geteuid();
  if (st.st_uid != me && st.st_uid != 0) {
    *err = path + ": owned by uid " + std::to_string(st.st_uid) + ", not by this user (uid " + std::to_string(me) +
           ") or root" + advice(s);
    return false;
  }
  if ((st.st_mode & (S_IWGRP | S_IWOTH)) && !(ancestor && (st.st_mode & S_ISVTX))) {
    *err = path + ": writable by " + std::string((st.st_mode & S_IWOTH) ? "others" : "group") + " (mode " +
           octal(st.st_mode) + "); fix with 'chmod go-w " + path + "'" + advice(s);
    return false;
  }
  return true;
}

}  // namespace

bool checkTrustedDirectory(const std::string& dir, const TrustSubject& s, std::string* err, std::string* real_path) {
  char real[PATH_MAX];
  if (!realpath(dir.c_str(), real)) {
    *err = dir + ": " + std::strerror(errno);
    return false;
  }
  std::string path = real;
  struct stat st;
  if (stat(path.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    *err = dir + ": not a directory";
    return false;
  }
  if (!checkStat(path, st, false, s, err)) return false;
  if (real_path) *real_path = path;
  while (path != "/") {
    const size_t slash = path.find_last_of('/');
    path = slash == 0 ? "/" : path.substr(0, slash);
    if (stat(path.c_str(), &st) != 0) {
      *err = path + ": " + std::strerror(errno);
      return false;
    }
    if (!checkStat(path, st, true, s, err)) return false;
  }
  return true;
}

bool readTrustedFile(const std::string& path, size_t max_bytes, bool check_permissions, bool private_file,
                     const TrustSubject& s, std::string* out, std::string* err) {
  const int fd = open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    *err = path + ": " + (errno == ELOOP ? std::string("is a symbolic link (refused: the file itself must be trusted)")
                                         : std::string(std::strerror(errno)));
    return false;
  }
  struct stat st;
  bool ok = fstat(fd, &st) == 0;
  if (!ok) *err = path + ": " + std::strerror(errno);
  if (ok && !S_ISREG(st.st_mode)) {
    *err = path + ": not a regular file";
    ok = false;
  }
  if (ok && check_permissions) ok = checkStat(path, st, false, s, err);
  if (ok && private_file && (st.st_mode & 077)) {
    *err = path + ": readable or writable by group or others (mode " + octal(st.st_mode) + "); fix with 'chmod 600 " +
           path + "'";
    ok = false;
  }
  if (ok && size_t(st.st_size) > max_bytes) {
    *err = path + ": " + std::to_string(st.st_size) + " bytes, more than the " + std::to_string(max_bytes) +
           " allowed";
    ok = false;
  }
  if (ok) {
    out->assign(size_t(st.st_size), '\0');
    size_t got = 0;
    while (got < out->size()) {
      const ssize_t n = read(fd, out->data() + got, out->size() - got);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      got += size_t(n);
    }
    if (got != out->size()) {
      *err = path + ": short read (the file changed while being read)";
      ok = false;
    }
  }
  close(fd);
  return ok;
}

}  // namespace tileshade
