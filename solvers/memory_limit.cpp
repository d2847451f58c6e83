#include "solvers/memory_limit.hpp"

#include "core/number_format.hpp"

#include <umfpack.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <algorithm>
#include <charconv>
#include <string_view>
#include <system_error>
#include <stdexcept>
#include <string>
#include <vector>

namespace opshock {

namespace {

// The first number in `file`, or 0 (missing, "max", unreadable).
double number_in(const char* file) {
  std::ifstream in(file);
  double value = 0.0;
  if (!(in >> value) || !(value > 0.0)) return 0.0;
  return value;
}

MemoryLimit find_memory_limit() {
  if (const char* text = std::getenv("OPSHOCK_MEMORY_LIMIT_MB"); text != nullptr) {
    // A decimal number, nothing around it, at least 1 MiB.
    const std::string_view value(text);
    double mb = 0.0;
    const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), mb);
    if (value.empty() || error != std::errc() || end != value.data() + value.size() ||
        !std::isfinite(mb) || mb < 1.0)
      throw std::invalid_argument(std::string("OPSHOCK_MEMORY_LIMIT_MB = '") + text +
                                  "' is not a number of MiB of at least 1");
    return {mb * 1024.0 * 1024.0, "OPSHOCK_MEMORY_LIMIT_MB"};
  }
  MemoryLimit limit{static_cast<double>(sysconf(_SC_PHYS_PAGES)) *
                        static_cast<double>(sysconf(_SC_PAGE_SIZE)),
                    "the machine's physical memory"};
  // The control groups of this process (/proc/self/cgroup lines "id:controllers:path"), each
  // level of their paths up to the root: the tightest memory limit among them.
  std::vector<std::string> files;
  std::ifstream groups("/proc/self/cgroup");
  for (std::string line; std::getline(groups, line);) {
    const std::size_t first = line.find(':'), second = line.find(':', first + 1);
    if (first == std::string::npos || second == std::string::npos) continue;
    const std::string controllers = line.substr(first + 1, second - first - 1);
    std::string path = line.substr(second + 1);
    for (;;) {
      if (controllers.empty()) files.push_back("/sys/fs/cgroup" + path + "/memory.max");
      if (controllers.find("memory") != std::string::npos)
        files.push_back("/sys/fs/cgroup/memory" + path + "/memory.limit_in_bytes");
      const std::size_t slash = path.find_last_of('/');
      if (slash == std::string::npos || path == "/") break;
      path = slash == 0 ? "/" : path.substr(0, slash);
    }
  }
  files.push_back("/sys/fs/cgroup/memory.max");  // a namespaced cgroup: its root is its own
  files.push_back("/sys/fs/cgroup/memory/memory.limit_in_bytes");
  for (const std::string& file : files) {
    const double cgroup = number_in(file.c_str());
    if (cgroup > 0.0 && cgroup < limit.bytes) limit = {cgroup, "the control group's memory limit"};
  }
  return limit;
}

// Entries of L and U of UMFPACK's symmetric-strategy factorization of the 5-point pattern on
// an nx x ny grid, from its symbolic analysis.
double five_point_lu_entries(int nx, int ny) {
  const int n = nx * ny;
  std::vector<int> col_ptr{0}, row_index;
  std::vector<double> values;  // a diagonally dominant operator, so the analysis sees no zeros
  col_ptr.reserve(static_cast<std::size_t>(n) + 1);
  row_index.reserve(5 * static_cast<std::size_t>(n));
  values.reserve(5 * static_cast<std::size_t>(n));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {  // column k's rows, ascending
      const int k = j * nx + i;
      const auto add = [&](int row) {
        row_index.push_back(row);
        values.push_back(row == k ? 4.0 : -1.0);
      };
      if (j > 0) add(k - nx);
      if (i > 0) add(k - 1);
      add(k);
      if (i < nx - 1) add(k + 1);
      if (j < ny - 1) add(k + nx);
      col_ptr.push_back(static_cast<int>(row_index.size()));
    }
  double control[UMFPACK_CONTROL], info[UMFPACK_INFO];
  umfpack_di_defaults(control);
  void* symbolic = nullptr;
  const int status = umfpack_di_symbolic(n, n, col_ptr.data(), row_index.data(), values.data(),
                                         &symbolic, control, info);
  if (symbolic) umfpack_di_free_symbolic(&symbolic);
  if (status != UMFPACK_OK)
    throw std::runtime_error("UMFPACK symbolic analysis of a " + std::to_string(nx) + " x " +
                             std::to_string(ny) + " grid failed, status " + std::to_string(status));
  return info[UMFPACK_SYMMETRIC_LUNZ];
}

}  // namespace

double lu_bytes_of_entries(double lu_entries, double unknowns) {
  return 30.0 * (lu_entries + unknowns);
}

double grid_lu_bytes(int nx, int ny) {
  return lu_bytes_of_entries(five_point_lu_entries(nx, ny), static_cast<double>(nx) * ny);
}

double predicted_grid_lu_bytes(int nx, int ny) {
  const double n = static_cast<double>(nx) * ny;
  constexpr double kAnalysedCells = 250000.0;
  if (n <= kAnalysedCells) return grid_lu_bytes(nx, ny);
  const double s = std::sqrt(kAnalysedCells / n);
  const int ax = std::max(2, static_cast<int>(std::lround(s * nx)));
  const int ay = std::max(2, static_cast<int>(std::lround(s * ny)));
  const int bx = std::max(2, ax / 2), by = std::max(2, ay / 2);
  const double ea = five_point_lu_entries(ax, ay), eb = five_point_lu_entries(bx, by);
  const double na = double(ax) * ay, nb = double(bx) * by;
  const double exponent = std::log(ea / eb) / std::log(na / nb);
  return lu_bytes_of_entries(ea * std::pow(n / na, exponent), n);
}

const MemoryLimit& memory_limit() {
  static const MemoryLimit limit = find_memory_limit();
  return limit;
}


MemoryLimitExceeded::MemoryLimitExceeded(double estimate_bytes, int unknowns,
                                         const std::string& basis)
    : std::runtime_error("the LU factorization of the " + std::to_string(unknowns) +
                         "-unknown system needs about " + describe_bytes_approximately(estimate_bytes) + " (" +
                         basis + "), more than the " + describe_bytes_approximately(memory_limit().bytes) +
                         " opshock may use (" + memory_limit().source + ")"),
      estimate_bytes_(estimate_bytes),
      limit_bytes_(memory_limit().bytes),
      unknowns_(unknowns) {}

}  // namespace opshock
