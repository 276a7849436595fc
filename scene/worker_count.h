// scene/worker_count.h — how many worker threads "0 = all cores" means (renderer, reference, bench).
#pragma once
#include <algorithm>
#include <thread>

namespace tileshade {

/// `requested` when positive, else one per hardware thread (at least one).
inline int workerCount(int requested) {
  return requested > 0 ? requested : std::max(1, int(std::thread::hardware_concurrency()));
}

}  // namespace tileshade
