#pragma once
// How many threads a run uses: solver.threads, where 0 means the cores this process may run on.

namespace opshock {

// The cores this process may run on: its CPU affinity mask (sched_getaffinity, which taskset,
// cgroups' cpusets and batch schedulers set), else std::thread::hardware_concurrency(); >= 1.
int usable_cores();

// solver.threads resolved: `requested` itself when > 0, usable_cores() for 0. Throws
// std::invalid_argument for a negative count.
int resolve_thread_count(int requested);

}  // namespace opshock
