// cli/watch_server.cpp — the live page of `watch --serve`: routes, the event stream, the page.
#include "cli/watch_server.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <httplib.h>

namespace tileshade::cli {

namespace {

/// The page: every value arrives by the event stream (no reload); the picture and views are
/// fetched again only when their id changes. The title carries generation, picture and state.
const char* const kPage = R"html(<!doctype html>
<html><head><meta charset="utf-8"><title>tileshade watch</title>
<style>
body{font:14px system-ui,sans-serif;background:#111;color:#ddd;margin:16px}
#status span{margin-right:18px} #error{color:#f77;white-space:pre-wrap;font:13px monospace}
img{image-rendering:pixelated;border:1px solid #333} .views{display:flex;flex-wrap:wrap;gap:10px}
.views figure{margin:0} figcaption{font-size:12px;color:#aaa;max-width:480px}
</style></head><body>
<h1>tileshade watch</h1>
<div id="status"><span>generation <b id="generation">-</b></span><span>frame <b id="frame">-</b></span>
<span>keys <b id="rebuilt">-</b> rebuilt, <b id="pending">-</b> pending, <b id="refused">-</b> refused</span>
<span id="busy"></span><span>frame time <b id="frame_ms">-</b> ms</span><span>last reload <b id="reload">-</b></span></div>
<pre id="error"></pre>
<p><img id="picture" alt="latest frame"> <a href="/report.html" target="_blank">full report of this frame</a></p>
<div class="views" id="views"></div>
<script>
let shown = -1;
function set(id, v) { document.getElementById(id).textContent = v; }
function update(s) {
  set('generation', s.generation); set('frame', s.frame); set('rebuilt', s.keys_rebuilt);
  set('pending', s.keys_pending); set('refused', s.keys_refused); set('frame_ms', s.frame_ms.toFixed(1));
  set('busy', s.busy ? 'rebuilding' : ''); set('error', s.last_error);
  const r = s.last_reload;
  set('reload', r ? 'first frame ' + (r.first_frame_s < 0 ? '-' : r.first_frame_s.toFixed(3) + ' s') + ', ' + r.compiles + ' compiles' : '-');
  if (s.picture !== shown) {
    shown = s.picture;
    document.getElementById('picture').src = '/frame.png?picture=' + s.picture;
    const views = document.getElementById('views');
    views.innerHTML = '';
    for (const v of s.views) {
      const f = document.createElement('figure');
      const i = document.createElement('img');
      i.src = '/view/' + v.name + '.png?picture=' + s.picture;
      const c = document.createElement('figcaption');
      c.textContent = v.name + ': ' + v.legend;
      f.appendChild(i); f.appendChild(c); views.appendChild(f);
    }
  }
  const err = s.last_error ? 'error: ' + s.last_error.split('\n')[0].slice(0, 160) : 'ok';
  document.title = 'tileshade watch | generation ' + s.generation + ' | picture ' + s.picture + ' | ' + err;
}
const events = new EventSource('/events');
events.onmessage = (e) => update(JSON.parse(e.data));
</script></body></html>
)html";

bool isLoopback(const std::string& host) {
  if (host == "localhost" || host == "::1") return true;
  in_addr a{};
  return inet_pton(AF_INET, host.c_str(), &a) == 1 && (ntohl(a.s_addr) >> 24) == 127;
}

/// Why host:port cannot be bound (errno text), or empty when it can.
std::string bindProblem(const std::string& host, int port) {
  const bool v6 = host.find(':') != std::string::npos;
  const int fd = socket(v6 ? AF_INET6 : AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return std::strerror(errno);
  int yes = 1;
  setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  int rc;
  if (v6) {
    sockaddr_in6 sa{};
    sa.sin6_family = AF_INET6;
    sa.sin6_port = htons(uint16_t(port));
    inet_pton(AF_INET6, host.c_str(), &sa.sin6_addr);
    rc = bind(fd, reinterpret_cast<sockaddr*>(&sa), sizeof sa);
  } else {
    sockaddr_in sa{};
    sa.sin_family = AF_INET;
    sa.sin_port = htons(uint16_t(port));
    if (inet_pton(AF_INET, host == "localhost" ? "127.0.0.1" : host.c_str(), &sa.sin_addr) != 1) {
      close(fd);
      return "not an IP address";
    }
    rc = bind(fd, reinterpret_cast<sockaddr*>(&sa), sizeof sa);
  }
  const std::string problem = rc == 0 ? "" : std::strerror(errno);
  close(fd);
  return problem;
}

}  // namespace

bool parseServeAddress(const std::string& text, bool allow_remote, std::string* host, int* port, std::string* err) {
  const size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    *err = "--serve '" + text + "': expected HOST:PORT, e.g. 127.0.0.1:8080";
    return false;
  }
  *host = text.substr(0, colon);
  if (host->size() > 2 && host->front() == '[' && host->back() == ']') *host = host->substr(1, host->size() - 2);
  const std::string p = text.substr(colon + 1);
  if (p.find_first_not_of("0123456789") != std::string::npos || p.size() > 5 || std::stoi(p) > 65535) {
    *err = "--serve '" + text + "': the port must be a number from 0 to 65535";
    return false;
  }
  *port = std::stoi(p);
  if (!allow_remote && !isLoopback(*host)) {
    *err = "--serve '" + text + "': " + *host +
           " is not a loopback address; the page would be reachable from other machines (add --serve-remote to allow it)";
    return false;
  }
  return true;
}

WatchServer::WatchServer() : server_(std::make_unique<httplib::Server>()) {}

WatchServer::~WatchServer() { stop(); }

bool WatchServer::start(const std::string& host, int port, std::string* err) {
  httplib::Server& s = *server_;
  s.set_keep_alive_timeout(1);
  s.Get("/", [](const httplib::Request&, httplib::Response& res) { res.set_content(kPage, "text/html; charset=utf-8"); });
  s.Get("/status.json", [this](const httplib::Request&, httplib::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    res.set_content(status_.dump(), "application/json");
  });
  s.Get("/frame.png", [this](const httplib::Request&, httplib::Response& res) {
    std::shared_ptr<const std::vector<uint8_t>> png;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      png = frame_png_;
    }
    if (!png) {
      res.status = 404;
      return;
    }
    res.set_header("Cache-Control", "no-store");
    res.set_content(reinterpret_cast<const char*>(png->data()), png->size(), "image/png");
  });
  s.Get(R"(/view/([a-z0-9_-]+)\.png)", [this](const httplib::Request& req, httplib::Response& res) {
    std::shared_ptr<const std::vector<uint8_t>> png;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = views_.find(req.matches[1].str());
      if (it != views_.end()) png = it->second;
    }
    if (!png) {
      res.status = 404;
      return;
    }
    res.set_header("Cache-Control", "no-store");
    res.set_content(reinterpret_cast<const char*>(png->data()), png->size(), "image/png");
  });
  s.Get("/report.html", [this](const httplib::Request&, httplib::Response& res) {
    std::shared_ptr<const std::string> page;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      page = report_;
    }
    if (!page || page->empty()) {
      res.status = 404;
      res.set_content("no frame recorded yet", "text/plain");
      return;
    }
    res.set_content(*page, "text/html; charset=utf-8");
  });
  s.Get("/events", [this](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-cache");
    auto sent = std::make_shared<uint64_t>(0);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++clients_;
    }
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, sent](size_t, httplib::DataSink& sink) {
          std::unique_lock<std::mutex> lock(mutex_);
          changed_.wait_for(lock, std::chrono::seconds(1), [&] { return stopping_ || sequence_ != *sent; });
          if (stopping_) return false;
          std::string message = ":\n\n";  // a comment keeps the stream alive
          if (sequence_ != *sent) {
            *sent = sequence_;
            message = "data: " + status_.dump() + "\n\n";
          }
          lock.unlock();
          return sink.write(message.data(), message.size());
        },
        [this](bool) {
          std::lock_guard<std::mutex> lock(mutex_);
          --clients_;
        });
  });
  if (port == 0) {
    port_ = s.bind_to_any_port(host);
    if (port_ <= 0) {
      *err = "cannot serve on " + host + ": " + bindProblem(host, 0);
      return false;
    }
  } else {
    if (!s.bind_to_port(host, port)) {
      const std::string why = bindProblem(host, port);
      *err = "cannot serve on " + host + ":" + std::to_string(port) + ": " + (why.empty() ? "bind failed" : why);
      return false;
    }
    port_ = port;
  }
  thread_ = std::thread([this] { server_->listen_after_bind(); });
  return true;
}

void WatchServer::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) {
    server_->stop();
    thread_.join();
  }
}

void WatchServer::setPicture(uint64_t picture, std::vector<uint8_t> frame_png, std::vector<View> views,
                             std::string report_html) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    picture_ = picture;
    frame_png_ = std::make_shared<const std::vector<uint8_t>>(std::move(frame_png));
    views_.clear();
    view_list_ = nlohmann::json::array();
    for (View& v : views) {
      view_list_.push_back({{"name", v.name}, {"legend", v.legend}});
      views_[v.name] = std::make_shared<const std::vector<uint8_t>>(std::move(v.png));
    }
    status_["views"] = view_list_;
    report_ = std::make_shared<const std::string>(std::move(report_html));
    status_["picture"] = picture_;
    ++sequence_;
  }
  changed_.notify_all();
}

void WatchServer::setStatus(nlohmann::json status) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    status["picture"] = picture_;
    status["views"] = view_list_;
    if (status == status_) return;
    status_ = std::move(status);
    ++sequence_;
  }
  changed_.notify_all();
}

size_t WatchServer::clients() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return clients_;
}

}  // namespace tileshade::cli
