// tests/support/temp_dir.h — a private directory under /tmp made for one test (mkdtemp) and removed
// with everything in it when the object goes. For what must live outside the deep build tree: a
// browser's singleton socket (a unix socket path is at most 107 bytes), a daemon's log that a
// less-privileged user must reach.
#pragma once
#include <stdlib.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace test {

class TempDir {
 public:
  /// PREFIX: the start of the directory's name, e.g. "ts-chromium" for /tmp/ts-chromium.XXXXXX.
  explicit TempDir(const std::string& prefix) {
    std::string tmpl = "/tmp/" + prefix + ".XXXXXX";
    if (mkdtemp(tmpl.data())) path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    if (!path_.empty()) std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  bool ok() const { return !path_.empty(); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace test
