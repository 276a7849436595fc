// live_reload/shader_watcher.h — inotify on the directories of the master shader's include graph:
// a save in place, a save by rename (write a temporary, rename it over the file), a delete or a
// re-create of any graph file is a change; a burst of such events is one change (debounced).
#pragma once
#include <chrono>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace tileshade::build {

class ShaderWatcher {
 public:
  ShaderWatcher() = default;
  ~ShaderWatcher();
  ShaderWatcher(const ShaderWatcher&) = delete;
  ShaderWatcher& operator=(const ShaderWatcher&) = delete;

  /// Starts inotify. Fails (with *err) when the kernel refuses an instance.
  bool open(std::string* err);
  /// Watches exactly these files (absolute paths) from now on, through their directories.
  bool watchFiles(const std::vector<std::string>& files, std::string* err);
  /// Waits up to timeout_ms for an event on a watched file, then keeps reading until no event
  /// came for quiet_ms (at most max_ms in all): the files that changed, sorted, or empty when
  /// nothing happened. *first_event is when the burst's first event was read.
  std::vector<std::string> waitForChange(int timeout_ms, int quiet_ms, int max_ms,
                                         std::chrono::steady_clock::time_point* first_event);
  /// Raw inotify events on watched files seen so far (a burst of 100 saves is many events).
  uint64_t eventCount() const { return events_; }

 private:
  /// Reads what is queued (waiting up to wait_ms); adds watched names to *changed.
  bool readEvents(int wait_ms, std::set<std::string>* changed);

  int fd_ = -1;
  std::map<int, std::string> dir_of_watch_;   ///< inotify watch descriptor -> directory
  std::set<std::string> files_;               ///< watched files, absolute
  uint64_t events_ = 0;
};

}  // namespace tileshade::build
