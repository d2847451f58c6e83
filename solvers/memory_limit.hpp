#pragma once
// The memory a factorization may take, and the refusal of one that would not fit: a grid too
// fine for the machine is refused after the symbolic analysis, before the numeric
// factorization allocates, instead of growing until the system kills the process.

#include <stdexcept>
#include <string>

namespace opshock {

// The memory opshock may use: the environment variable OPSHOCK_MEMORY_LIMIT_MB when set (a
// decimal number of MiB, at least 1, e.g. a batch job's allocation), else the smallest of the
// machine's physical memory and the limits of this process's control groups and of their
// parents (cgroup v2 memory.max, v1 memory.limit_in_bytes). Read once. A malformed
// OPSHOCK_MEMORY_LIMIT_MB throws std::invalid_argument naming it.
struct MemoryLimit {
  double bytes = 0.0;
  std::string source;  // "OPSHOCK_MEMORY_LIMIT_MB", "the control group's limit", ...
};
const MemoryLimit& memory_limit();

// A factorization whose estimated memory exceeds memory_limit().
class MemoryLimitExceeded : public std::runtime_error {
 public:
  MemoryLimitExceeded(double estimate_bytes, int unknowns, const std::string& basis);
  double estimate_bytes() const { return estimate_bytes_; }
  double limit_bytes() const { return limit_bytes_; }
  int unknowns() const { return unknowns_; }

 private:
  double estimate_bytes_;
  double limit_bytes_;
  int unknowns_;
};

// The bytes the UMFPACK factorization of a 5-point operator on an nx x ny grid (the Reynolds
// Jacobian's pattern) takes, as UmfpackSolver::check_memory estimates them, predicted before
// anything of that size is built: from the symbolic analysis of the grid's pattern itself up to
// 250 000 cells, beyond that from two scaled copies of the grid (about 250 000 and 62 500
// cells, the same aspect), extrapolated with their growth exponent of the factors' entries in
// the cell count (AMD's fill on 2-D grids grows a little faster than n).
double predicted_grid_lu_bytes(int nx, int ny);
// The same from the symbolic analysis of the whole nx x ny grid's pattern (any size).
double grid_lu_bytes(int nx, int ny);

// The bytes a factorization with `lu_entries` entries in L and U of `unknowns` unknowns takes at
// its peak: 12 an entry (a value and a row index) in UMFPACK's factors and 18 in the copies
// UmfpackSolver solves with (L once, U as UMFPACK gives it and by rows), made while UMFPACK's
// are still held; more than UMFPACK's frontal work space during the factorization (half as
// much again as its factors).
double lu_bytes_of_entries(double lu_entries, double unknowns);


}  // namespace opshock
