#include "core/thread_count.hpp"

#include <sched.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <thread>

namespace opshock {

int usable_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) {
    const int count = CPU_COUNT(&set);
    if (count > 0) return count;
  }
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

int resolve_thread_count(int requested) {
  if (requested < 0)
    throw std::invalid_argument(
        "solver.threads must be >= 0 (0: the cores this process may use), not " +
        std::to_string(requested));
  return requested > 0 ? requested : usable_cores();
}

}  // namespace opshock
