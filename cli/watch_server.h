// cli/watch_server.h — `watch --serve HOST:PORT`: a live page (cpp-httplib) with the latest frame,
// the per-subtile views of the visualisation report, the generation, the rebuild progress and the
// last compile error, updated by Server-Sent Events. Loopback only unless allowed.
#pragma once
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

namespace httplib {
class Server;
}

namespace tileshade::cli {

/// "127.0.0.1:8080" -> host, port (0: any free port). False with *err naming the problem; a
/// host that is not loopback (127.x.y.z, ::1, localhost) is refused unless allow_remote.
bool parseServeAddress(const std::string& text, bool allow_remote, std::string* host, int* port, std::string* err);

class WatchServer {
 public:
  WatchServer();
  ~WatchServer();
  WatchServer(const WatchServer&) = delete;
  WatchServer& operator=(const WatchServer&) = delete;

  /// Binds host:port (port 0: a free one) and serves on a thread. False with *err ("address
  /// already in use", ...) when it cannot listen.
  bool start(const std::string& host, int port, std::string* err);
  int port() const { return port_; }
  /// Stops serving; open event streams end.
  void stop();

  struct View {
    std::string name, legend;
    std::vector<uint8_t> png;
  };
  /// A new picture: the frame's PNG, each view's PNG and the report page (may be empty).
  /// `picture` identifies it (the generation it was rendered with).
  void setPicture(uint64_t picture, std::vector<uint8_t> frame_png, std::vector<View> views, std::string report_html);
  /// The status object sent to every page (generation, keys, last error, ...); an event goes out
  /// when it differs from the last one sent.
  void setStatus(nlohmann::json status);
  /// Event streams open now (pages showing the status).
  size_t clients() const;

 private:
  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;
  int port_ = 0;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  bool stopping_ = false;
  uint64_t sequence_ = 0;  ///< bumped whenever status_ or the picture changes
  nlohmann::json status_ = nlohmann::json::object();
  uint64_t picture_ = 0;
  nlohmann::json view_list_ = nlohmann::json::array();  ///< name and legend of each view
  std::shared_ptr<const std::vector<uint8_t>> frame_png_;
  std::map<std::string, std::shared_ptr<const std::vector<uint8_t>>> views_;
  std::shared_ptr<const std::string> report_;
  size_t clients_ = 0;
};

}  // namespace tileshade::cli
