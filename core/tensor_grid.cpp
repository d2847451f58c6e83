#include "core/tensor_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace opshock {
namespace {

// Features closer than this (relative to the length) are one feature, and a feature this
// close to a face already lies on it.
constexpr double kRelativeCoincidenceTolerance = 1e-12;
// Each widening of the bumps when the growth bound is not met multiplies w by this.
constexpr double kWidthGrowthFactor = 1.25;
// w grows at most kMaxWidenings times (1.25^200 ~ 1e19: the density is then uniform).
constexpr int kMaxWidenings = 200;
constexpr int kMaxInversionIterations = 200;

std::string format_value(double value) {
  std::ostringstream out;
  out.precision(12);
  out << value;
  return out.str();
}

[[noreturn]] void invariant_broken(const char* what) {
  std::fprintf(stderr, "opshock: broken invariant in make_clustered_grid: %s\n", what);
  std::abort();
}

struct Bump {
  double center;
  double amplitude;
};

// g(s) = 1 + sum a exp(-|s - c| / w) and its primitive G(s) = integral_0^s g, in closed form.
class Density {
 public:
  Density(std::vector<Bump> bumps, double width) : bumps_(std::move(bumps)), width_(width) {}

  double g(double s) const {
    double value = 1.0;
    for (const Bump& b : bumps_) value += b.amplitude * std::exp(-std::abs(s - b.center) / width_);
    return value;
  }

  double primitive(double s) const {
    double value = s;
    for (const Bump& b : bumps_) {
      const double w = width_;
      const double c = b.center;
      // integral_0^s exp(-|t - c| / w) dt for c >= 0.
      const double part = s <= c ? w * (std::exp((s - c) / w) - std::exp(-c / w))
                                 : w * ((1.0 - std::exp(-c / w)) + (1.0 - std::exp(-(s - c) / w)));
      value += b.amplitude * part;
    }
    return value;
  }

  // The s in [lo, hi] with G(s) = target (G(lo) <= target <= G(hi)): Newton safeguarded by
  // bisection; G is strictly increasing since g >= 1.
  double invert(double target, double lo, double hi) const {
    double s = 0.5 * (lo + hi);
    const double tolerance =
        4.0 * std::numeric_limits<double>::epsilon() * std::max(std::abs(hi), 1e-300);
    for (int iteration = 0; iteration < kMaxInversionIterations; ++iteration) {
      const double residual = primitive(s) - target;
      if (residual > 0.0) {
        hi = s;
      } else {
        lo = s;
      }
      double next = s - residual / g(s);
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      if (std::abs(next - s) <= tolerance || hi - lo <= tolerance) return next;
      s = next;
    }
    return s;
  }

 private:
  std::vector<Bump> bumps_;
  double width_;
};

// Faces a+1 .. b-1 placed so that each cell of [faces[a], faces[b]] holds the same integral
// of g.
void equidistribute_segment(const Density& density, std::vector<double>& faces, int a, int b) {
  const double g_a = density.primitive(faces[a]);
  const double g_b = density.primitive(faces[b]);
  const int cells = b - a;
  for (int i = a + 1; i < b; ++i) {
    const double target = g_a + (g_b - g_a) * static_cast<double>(i - a) / cells;
    faces[i] = density.invert(target, faces[i - 1], faces[b]);
  }
}

double width_ratio(const std::vector<double>& faces, int cell) {
  const double h0 = faces[cell + 1] - faces[cell];
  const double h1 = faces[cell + 2] - faces[cell + 1];
  return h0 > h1 ? h0 / h1 : h1 / h0;
}

bool strictly_increasing(const std::vector<double>& faces, int first, int last) {
  for (int i = first; i < last; ++i) {
    if (!(faces[i + 1] > faces[i])) return false;
  }
  return true;
}

double max_ratio(const std::vector<double>& faces) {
  double worst = 1.0;
  const int cells = static_cast<int>(faces.size()) - 1;
  for (int c = 0; c + 1 < cells; ++c) worst = std::max(worst, width_ratio(faces, c));
  return worst;
}

}  // namespace

Grid1D grid_from_faces(std::vector<double> faces) {
  if (faces.size() < 2) {
    throw std::invalid_argument("grid_from_faces: need at least 2 faces, got " +
                                std::to_string(faces.size()));
  }
  if (faces.front() != 0.0) {
    throw std::invalid_argument("grid_from_faces: faces[0] must be 0, got " +
                                format_value(faces.front()));
  }
  for (std::size_t i = 0; i < faces.size(); ++i) {
    if (!std::isfinite(faces[i])) {
      throw std::invalid_argument("grid_from_faces: faces[" + std::to_string(i) +
                                  "] is not finite");
    }
    if (i > 0 && !(faces[i] > faces[i - 1])) {
      throw std::invalid_argument("grid_from_faces: faces must increase strictly, but faces[" +
                                  std::to_string(i) + "] = " + format_value(faces[i]) +
                                  " <= faces[" + std::to_string(i - 1) +
                                  "] = " + format_value(faces[i - 1]));
    }
  }
  Grid1D grid;
  grid.faces = std::move(faces);
  const std::size_t n = grid.faces.size() - 1;
  grid.centers.resize(n);
  grid.widths.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    grid.centers[i] = 0.5 * (grid.faces[i] + grid.faces[i + 1]);
    grid.widths[i] = grid.faces[i + 1] - grid.faces[i];
  }
  return grid;
}

Grid1D make_uniform_grid(double length, int cells) {
  if (!(length > 0.0) || !std::isfinite(length)) {
    throw std::invalid_argument("make_uniform_grid: length must be positive and finite, got " +
                                format_value(length));
  }
  if (cells < 1) {
    throw std::invalid_argument("make_uniform_grid: cells must be >= 1, got " +
                                std::to_string(cells));
  }
  std::vector<double> faces(static_cast<std::size_t>(cells) + 1);
  for (int i = 0; i <= cells; ++i) faces[i] = length * static_cast<double>(i) / cells;
  faces.back() = length;
  return grid_from_faces(std::move(faces));
}

void ClusteringOptions::validate() const {
  auto fail = [](const std::string& field, double value, const std::string& rule) {
    throw std::invalid_argument("ClusteringOptions: " + field + " = " + format_value(value) +
                                " is invalid: " + rule);
  };
  if (!(feature_amplitude >= 0.0) || !std::isfinite(feature_amplitude)) {
    fail("feature_amplitude", feature_amplitude, "must be finite and >= 0");
  }
  if (!(start_amplitude >= 0.0) || !std::isfinite(start_amplitude)) {
    fail("start_amplitude", start_amplitude, "must be finite and >= 0");
  }
  if (!(end_amplitude >= 0.0) || !std::isfinite(end_amplitude)) {
    fail("end_amplitude", end_amplitude, "must be finite and >= 0");
  }
  if (!(width_fraction > 0.0) || !std::isfinite(width_fraction)) {
    fail("width_fraction", width_fraction, "must be finite and > 0");
  }
  if (!(max_growth_ratio > 1.0) || !std::isfinite(max_growth_ratio)) {
    fail("max_growth_ratio", max_growth_ratio, "must be finite and > 1");
  }
  if (!(min_snap_ratio > 0.0 && min_snap_ratio < 1.0)) {
    fail("min_snap_ratio", min_snap_ratio, "must lie in (0, 1)");
  }
}

namespace {

// Throws std::invalid_argument naming the bad argument: length, cells, an option or a feature
// outside [0, length].
void check_clustered_grid_input(double length, int cells, const ClusteringOptions& options) {
  if (!(length > 0.0) || !std::isfinite(length)) {
    throw std::invalid_argument("make_clustered_grid: length must be positive and finite, got " +
                                format_value(length));
  }
  if (cells < 2) {
    throw std::invalid_argument("make_clustered_grid: cells must be >= 2, got " +
                                std::to_string(cells));
  }
  options.validate();
  for (std::size_t k = 0; k < options.features.size(); ++k) {
    const double s = options.features[k];
    if (!std::isfinite(s) || s < 0.0 || s > length) {
      throw std::invalid_argument("make_clustered_grid: features[" + std::to_string(k) +
                                  "] = " + format_value(s) +
                                  " lies outside [0, length = " + format_value(length) + "]");
    }
  }
}

// The features sorted, each kept only if more than `tolerance` above the last one kept.
std::vector<double> distinct_features(std::vector<double> features, double tolerance) {
  std::sort(features.begin(), features.end());
  std::vector<double> unique_features;
  for (double s : features) {
    if (unique_features.empty() || s - unique_features.back() > tolerance) {
      unique_features.push_back(s);
    }
  }
  return unique_features;
}

// The density's bumps: one per feature, then one at each end, each with a positive amplitude.
std::vector<Bump> clustering_bumps(const std::vector<double>& unique_features, double length,
                                   const ClusteringOptions& options) {
  std::vector<Bump> bumps;
  if (options.feature_amplitude > 0.0) {
    for (double s : unique_features) bumps.push_back({s, options.feature_amplitude});
  }
  if (options.start_amplitude > 0.0) bumps.push_back({0.0, options.start_amplitude});
  if (options.end_amplitude > 0.0) bumps.push_back({length, options.end_amplitude});
  return bumps;
}

// The n + 1 faces of [0, length] equidistributing the density of `bumps`, its width widened
// by kWidthGrowthFactor (at most kMaxWidenings times) until neighbour cells differ by at most
// max_growth_ratio; `density` is left as the one the faces equidistribute.
std::vector<double> equidistributed_faces(const std::vector<Bump>& bumps, double length, int n,
                                          const ClusteringOptions& options, Density& density) {
  std::vector<double> faces(static_cast<std::size_t>(n) + 1);
  double width = options.width_fraction * length;
  for (int widening = 0;; ++widening) {
    density = Density(bumps, width);
    faces.front() = 0.0;
    faces.back() = length;
    equidistribute_segment(density, faces, 0, n);
    if (bumps.empty() || max_ratio(faces) <= options.max_growth_ratio ||
        widening == kMaxWidenings) {
      break;
    }
    width *= kWidthGrowthFactor;
  }
  if (!strictly_increasing(faces, 0, n)) invariant_broken("equidistributed faces not increasing");
  return faces;
}

// Moves a face onto each interior feature, nearest (relative to its cell) first: the nearest
// face, else its neighbour on the feature's side, when neither is anchored yet and the faces
// between the neighbouring anchored ones, equidistributed again, keep every touched neighbour
// pair within 1 / min_snap_ratio. A feature within `tolerance` of an end or of an anchored
// face is left as it is.
void snap_faces_to_features(std::vector<double>& faces, const Density& density,
                            const std::vector<double>& unique_features, double length,
                            double tolerance, const ClusteringOptions& options) {
  const int n = static_cast<int>(faces.size()) - 1;
  std::vector<char> anchored(faces.size(), 0);
  anchored.front() = 1;
  anchored.back() = 1;

  auto nearest_face = [&](double s) {
    const auto it = std::lower_bound(faces.begin(), faces.end(), s);
    int upper = static_cast<int>(it - faces.begin());
    upper = std::clamp(upper, 1, n);
    const int lower = upper - 1;
    return (s - faces[lower] <= faces[upper] - s) ? lower : upper;
  };

  // Nearest first: distance to the nearest face in units of the adjacent cell's width.
  std::vector<std::pair<double, double>> order;  // (relative distance, feature)
  for (double s : unique_features) {
    if (s <= tolerance || s >= length - tolerance) continue;  // on an end face already
    const int f = nearest_face(s);
    const int cell = std::clamp(s < faces[f] ? f - 1 : f, 0, n - 1);
    order.emplace_back(std::abs(s - faces[f]) / (faces[cell + 1] - faces[cell]), s);
  }
  std::sort(order.begin(), order.end());

  std::vector<double> trial;
  for (const auto& entry : order) {
    const double s = entry.second;
    const int f = nearest_face(s);
    if (anchored[f] && std::abs(faces[f] - s) <= tolerance) continue;  // already on a face
    const int other = s < faces[f] ? f - 1 : f + 1;
    for (int candidate : {f, other}) {
      if (candidate <= 0 || candidate >= n || anchored[candidate]) continue;
      int a = candidate - 1;
      while (!anchored[a]) --a;
      int b = candidate + 1;
      while (!anchored[b]) ++b;
      if (!(s > faces[a] && s < faces[b])) continue;
      trial = faces;
      trial[candidate] = s;
      equidistribute_segment(density, trial, a, candidate);
      equidistribute_segment(density, trial, candidate, b);
      if (!strictly_increasing(trial, a, b)) continue;
      // Every neighbour pair touching the changed cells [a, b).
      bool acceptable = true;
      for (int c = std::max(a - 1, 0); c + 1 <= std::min(b, n - 1); ++c) {
        if (width_ratio(trial, c) * options.min_snap_ratio > 1.0) {
          acceptable = false;
          break;
        }
      }
      if (!acceptable) continue;
      faces.swap(trial);
      anchored[candidate] = 1;
      break;
    }
  }
}

}  // namespace

Grid1D make_clustered_grid(double length, int cells, const ClusteringOptions& options) {
  check_clustered_grid_input(length, cells, options);
  const double tolerance = kRelativeCoincidenceTolerance * length;
  const std::vector<double> unique_features = distinct_features(options.features, tolerance);
  const std::vector<Bump> bumps = clustering_bumps(unique_features, length, options);

  const int n = cells;
  Density density(bumps, options.width_fraction * length);
  std::vector<double> faces = equidistributed_faces(bumps, length, n, options, density);
  if (options.snap)
    snap_faces_to_features(faces, density, unique_features, length, tolerance, options);

  faces.front() = 0.0;
  faces.back() = length;
  if (!strictly_increasing(faces, 0, n)) invariant_broken("snapped faces not increasing");
  return grid_from_faces(std::move(faces));
}

double max_growth_ratio(const Grid1D& grid) {
  double worst = 1.0;
  for (int c = 0; c + 1 < grid.cells(); ++c) {
    const double h0 = grid.widths[c];
    const double h1 = grid.widths[c + 1];
    worst = std::max(worst, h0 > h1 ? h0 / h1 : h1 / h0);
  }
  return worst;
}

}  // namespace opshock
