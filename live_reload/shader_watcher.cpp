// live_reload/shader_watcher.cpp — directory watches, event filtering, debouncing.
#include "live_reload/shader_watcher.h"

#include <poll.h>
#include <sys/inotify.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace tileshade::build {

namespace {
constexpr uint32_t kMask = IN_CLOSE_WRITE | IN_MOVED_TO | IN_MOVED_FROM | IN_CREATE | IN_DELETE | IN_ATTRIB |
                           IN_MODIFY | IN_DELETE_SELF | IN_MOVE_SELF;
}

ShaderWatcher::~ShaderWatcher() {
  if (fd_ >= 0) close(fd_);
}

bool ShaderWatcher::open(std::string* err) {
  fd_ = inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  if (fd_ < 0) {
    *err = std::string("inotify: ") + std::strerror(errno);
    return false;
  }
  return true;
}

bool ShaderWatcher::watchFiles(const std::vector<std::string>& files, std::string* err) {
  std::set<std::string> dirs;
  for (const std::string& f : files) dirs.insert(std::filesystem::path(f).parent_path().string());
  for (auto it = dir_of_watch_.begin(); it != dir_of_watch_.end();) {
    if (dirs.count(it->second)) {
      dirs.erase(it->second);  // already watched
      ++it;
    } else {
      inotify_rm_watch(fd_, it->first);
      it = dir_of_watch_.erase(it);
    }
  }
  for (const std::string& d : dirs) {
    const int wd = inotify_add_watch(fd_, d.c_str(), kMask);
    if (wd < 0) {
      *err = "cannot watch " + d + ": " + std::strerror(errno);
      return false;
    }
    dir_of_watch_[wd] = d;
  }
  files_ = std::set<std::string>(files.begin(), files.end());
  return true;
}

bool ShaderWatcher::readEvents(int wait_ms, std::set<std::string>* changed) {
  pollfd p{fd_, POLLIN, 0};
  if (poll(&p, 1, wait_ms) <= 0) return false;
  alignas(inotify_event) char buf[16384];
  bool any = false;
  for (;;) {
    const ssize_t n = read(fd_, buf, sizeof buf);
    if (n <= 0) break;
    for (ssize_t at = 0; at < n;) {
      const auto* e = reinterpret_cast<const inotify_event*>(buf + at);
      at += ssize_t(sizeof(inotify_event) + e->len);
      const auto dir = dir_of_watch_.find(e->wd);
      if (dir == dir_of_watch_.end()) continue;
      if (e->mask & (IN_DELETE_SELF | IN_MOVE_SELF)) {  // the folder itself went: every file in it changed
        for (const std::string& f : files_)
          if (std::filesystem::path(f).parent_path() == dir->second) changed->insert(f);
        ++events_;
        any = true;
        continue;
      }
      if (!e->len) continue;
      const std::string path = dir->second + "/" + e->name;
      if (!files_.count(path)) continue;  // an editor's temporary, another file
      changed->insert(path);
      ++events_;
      any = true;
    }
  }
  return any;
}

std::vector<std::string> ShaderWatcher::waitForChange(int timeout_ms, int quiet_ms, int max_ms,
                                                      std::chrono::steady_clock::time_point* first_event) {
  std::set<std::string> changed;
  if (fd_ < 0 || !readEvents(timeout_ms, &changed)) return {};
  const auto start = std::chrono::steady_clock::now();
  if (first_event) *first_event = start;
  for (;;) {
    const auto spent = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - start);
    const int left = max_ms - int(spent.count());
    if (left <= 0 || !readEvents(std::min(quiet_ms, left), &changed)) break;
  }
  return std::vector<std::string>(changed.begin(), changed.end());
}

}  // namespace tileshade::build
