// build_tools/local_build.cpp — a work queue of blob requests drained by -j builder threads.
#include "build_tools/local_build.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <thread>

#include "build_tools/progress_line.h"

namespace tileshade::build {

LocalBuildRun runLocalBuild(std::vector<BlobCompileRequest> requests, const std::string& cache_dir, int jobs,
                            bool terminal, std::ostream& log) {
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  // Keys with more features compile longer: started first, they do not end the build alone.
  std::sort(requests.begin(), requests.end(), [](const BlobCompileRequest& a, const BlobCompileRequest& b) {
    const int fa = std::popcount(a.key.bits), fb = std::popcount(b.key.bits);
    return fa != fb ? fa > fb : a.stem() < b.stem();
  });
  LocalBuildRun run;
  run.total = requests.size();
  std::atomic<size_t> next{0};
  std::mutex mutex;  // run, log
  bool status_shown = false;
  auto report = [&](const BlobCompileRequest& req, const BuildOneResult& r) {
    std::lock_guard<std::mutex> lock(mutex);
    ++run.finished;
    if (terminal && status_shown) log << "\r\033[K";
    status_shown = false;
    if (!r.ok()) {
      run.failed.push_back(req.stem());
      if (run.first_error.empty())
        run.first_error = r.error + (r.compile.diagnostics.empty() ? "" : "\n" + r.compile.diagnostics.substr(0, 2000));
      log << "FAILED: " << req.stem() << ": " << r.error << "\n";
      if (!r.compile.diagnostics.empty()) log << r.compile.diagnostics;
      if (!r.compile.diagnostics.empty() && r.compile.diagnostics.back() != '\n') log << "\n";
    }
    if (r.ok() && r.up_to_date && run.finished < run.total) return;  // nothing to show
    const double e = elapsed();
    const std::string line = progressLine(run.finished, run.total, run.failed.size(), e);
    const std::string what = req.stem() + (r.up_to_date ? " up to date" : r.record.cached ? " cached" : "");
    if (terminal) {
      log << "\r\033[K" << line << "  " << what << std::flush;
      status_shown = true;
    } else {
      log << line << "  " << what << "\n";
    }
  };
  // The first compile of the process runs alone: LLVM creates some of its statics on first use
  // (the statistics registry and its lock, option tables), and a second compiling thread must find
  // them made. ThreadSanitizer, which cannot see into the uninstrumented libLLVM, reported their
  // creation as a race. Requests served from the cache or up to date compile nothing and do not count.
  // It is taken from the back (the fewest features, the shortest compiles), so the other
  // threads wait as little as possible; the threads then drain [next, end) from the front.
  size_t end = requests.size();
  while (end > 0) {
    const size_t i = --end;
    requests[i].keep_current = true;
    const BuildOneResult r = buildOne(requests[i], cache_dir);
    report(requests[i], r);
    if (!r.up_to_date && !r.record.cached) break;
  }
  auto worker = [&] {
    for (size_t i = next++; i < end; i = next++) {
      requests[i].keep_current = true;
      report(requests[i], buildOne(requests[i], cache_dir));
    }
  };
  const size_t threads = std::min(end, size_t(std::max(1, jobs)));
  std::vector<std::thread> pool;
  for (size_t t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (terminal && status_shown) log << "\n";
  run.seconds = elapsed();
  return run;
}

}  // namespace tileshade::build
