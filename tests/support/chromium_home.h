// tests/support/chromium_home.h — a short-lived private directory for one headless Chromium: its
// profile and, through TMPDIR, its singleton socket (which must fit a unix socket path, so it lives
// under /tmp, not the deep build tree), removed when the test is done with the browser.
#pragma once
#include <stdlib.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace test {

class ChromiumHome {
 public:
  ChromiumHome() {
    char tmpl[] = "/tmp/ts-chromium.XXXXXX";
    if (mkdtemp(tmpl)) path_ = tmpl;
  }
  ~ChromiumHome() {
    std::error_code ec;
    if (!path_.empty()) std::filesystem::remove_all(path_, ec);
  }
  ChromiumHome(const ChromiumHome&) = delete;
  ChromiumHome& operator=(const ChromiumHome&) = delete;
  bool ok() const { return !path_.empty(); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace test
