// Runs independent jobs (pieces) on a few threads. The calling thread works too and is the only
// one that reports progress, so callbacks (a VTK progress event, a GUI bar) never run on a
// worker thread.
#pragma once
#include "gatun/Status.h"

#include <algorithm>
#include <atomic>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace gatun {

/// Calls job(i) for i in [0, count) on up to `threads` threads (0: all cores) and returns the
/// first failure by index. `progress(done)` runs on the calling thread after each job it
/// finishes; returning false stops the remaining jobs ("cancelled").
inline Status parallelFor(size_t count, unsigned threads, const std::function<Status(size_t)>& job,
                          const std::function<bool(size_t)>& progress = {}) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = unsigned(std::min<size_t>(threads, std::max<size_t>(count, 1)));
  std::vector<Status> results(count);
  std::atomic<size_t> next{0}, done{0};
  std::atomic<bool> stop{false};
  auto work = [&](bool caller) {
    for (size_t i; !stop && (i = next++) < count;) {
      results[i] = job(i);
      if (!results[i]) stop = true;
      const size_t finished = ++done;
      if (caller && progress && !progress(finished)) stop = true;
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work, false);
  work(true);
  for (auto& t : pool) t.join();
  for (const Status& s : results)
    if (!s) return s;
  if (done < count) return {StatusCode::InvalidArgument, "cancelled"};
  return Status::ok();
}

} // namespace gatun
