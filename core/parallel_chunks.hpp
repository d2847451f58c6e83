#pragma once
// A loop shared among threads, for work whose iterations write disjoint outputs.

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <system_error>
#include <thread>

namespace opshock {

// Calls body(begin, end) over [0, count) in chunks of `chunk` indices, on the calling thread
// and up to threads - 1 helper threads started for the call. Chunks are handed out as threads
// become free, and the call returns when every chunk is done: it waits only for chunks a
// helper took, never for a helper to start, so on a machine shared with other jobs a helper
// the system does not run soon costs the call nothing but its start (the call's thread then
// does the chunks itself), and a helper that takes a chunk and is then held back costs at
// most that chunk. A helper that finds no chunk left ends without touching `body`. No thread
// outlives its work or waits on a core between calls (docs/performance.md: OpenMP's spinning
// workers cost a run on such a machine more than its threads gained). Each index belongs to
// exactly one call of body, which must not throw. threads <= 1: body(0, count) here.
template <class Body>
void parallel_chunks(int threads, int count, int chunk, const Body& body) {
  if (count <= 0) return;
  const int chunks = (count + chunk - 1) / chunk;
  const int team_size = std::min(threads, chunks);
  if (team_size <= 1) {
    body(0, count);
    return;
  }
  // What a helper may still touch after the call returned: only `next` (finding no chunk).
  struct Progress {
    std::atomic<int> next{0};
    std::mutex mutex;
    std::condition_variable all_done;
    int done = 0;  // chunks finished
  };
  const auto progress = std::make_shared<Progress>();
  const Body* work_body = &body;
  const auto work = [progress, work_body, count, chunk] {
    for (;;) {
      const int begin = progress->next.fetch_add(chunk, std::memory_order_relaxed);
      if (begin >= count) return;
      (*work_body)(begin, std::min(count, begin + chunk));
      std::lock_guard<std::mutex> lock(progress->mutex);
      ++progress->done;
      progress->all_done.notify_one();
    }
  };
  for (int t = 1; t < team_size; ++t) {
    try {
      std::thread(work).detach();
    } catch (const std::system_error&) {
      break;  // no thread to be had: the calling thread does the rest
    }
  }
  work();
  std::unique_lock<std::mutex> lock(progress->mutex);
  progress->all_done.wait(lock, [&] { return progress->done == chunks; });
}

}  // namespace opshock
