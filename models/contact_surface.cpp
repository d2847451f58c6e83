#include "models/contact_surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace opshock {

namespace {

// How far past an edge the depth beyond it is probed [m].
constexpr double kEdgeProbe_m = 1e-9;
// A step deeper than this counts as an edge [m].
constexpr double kStepTolerance_m = 1e-15;

Eigen::Vector2d nearest_on_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                                   const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return a + t * ab;
}

}  // namespace

ContactSurface::ContactSurface(const SliderGeometry& slider, double blend_m, int screening_cells,
                               int patch_elements)
    : slider_(slider),
      blend_m_(blend_m),
      patch_elements_(patch_elements),
      length_m_(slider.params().length_m),
      width_m_(slider.params().width_m) {
  if (!(std::isfinite(blend_m) && blend_m >= 0.0))
    throw std::invalid_argument("ContactSurface: the edge blend radius must be >= 0 m, got " +
                                std::to_string(blend_m));
  if (screening_cells < 8 || screening_cells > 4096)
    throw std::invalid_argument("ContactSurface: screening cells must be in [8, 4096], got " +
                                std::to_string(screening_cells));
  if (patch_elements < 4 || patch_elements > 64)
    throw std::invalid_argument("ContactSurface: patch elements must be in [4, 64], got " +
                                std::to_string(patch_elements));
  cell_m_ = std::max(length_m_, width_m_) / screening_cells;
  nx_ = std::max(1, static_cast<int>(std::ceil(length_m_ / cell_m_ - 1e-9)));
  ny_ = std::max(1, static_cast<int>(std::ceil(width_m_ / cell_m_ - 1e-9)));

  // The polygon edges and, per cell, those within the blend radius of it.
  for (const RecessLayer& layer : slider.params().layers)
    for (const Polygon& poly : layer.polygons)
      for (std::size_t k = 0; k < poly.size(); ++k) {
        const Point2D &a = poly[k], &b = poly[(k + 1) % poly.size()];
        segments_.push_back({Eigen::Vector2d(a.x_m, a.y_m), Eigen::Vector2d(b.x_m, b.y_m)});
      }
  cell_segments_.assign(static_cast<std::size_t>(nx_ * ny_), {});
  // Calls f(cell index) for each cell within the blend radius and a cell of segment g.
  const auto for_cells_near = [&](const Segment& g, const auto& f) {
    const auto lower = [&](double v) {
      return std::max(0, static_cast<int>((v - blend_m_) / cell_m_) - 1);
    };
    const auto upper = [&](double v, int n) {
      return std::min(n - 1, static_cast<int>((v + blend_m_) / cell_m_) + 1);
    };
    const int i0 = lower(std::min(g.a.x(), g.b.x())), i1 = upper(std::max(g.a.x(), g.b.x()), nx_);
    const int j0 = lower(std::min(g.a.y(), g.b.y())), j1 = upper(std::max(g.a.y(), g.b.y()), ny_);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) f(static_cast<std::size_t>(i + nx_ * j));
  };
  // Cells with a polygon edge within the blend radius and a cell (the same ranges as the
  // blend's segments, whatever the radius).
  std::vector<char> near_edge(static_cast<std::size_t>(nx_ * ny_), 0);
  for (const Segment& g : segments_) for_cells_near(g, [&](std::size_t c) { near_edge[c] = 1; });
  if (blend_m_ > 0.0) {
    for (std::size_t s = 0; s < segments_.size(); ++s)
      for_cells_near(segments_[s], [&](std::size_t c) {
        cell_segments_[c].push_back(static_cast<int>(s));
      });
  }

  // Lowest sharp gap per cell: a half-cell raster (corners, edge midpoints, centres) clipped
  // to the slider, for the profile,
  cell_min_gap_m_.assign(static_cast<std::size_t>(nx_ * ny_), std::numeric_limits<double>::infinity());
  const double half = 0.5 * cell_m_;
  const int raster_nx = 2 * nx_ + 1;
  std::vector<double> raster(static_cast<std::size_t>(raster_nx * (2 * ny_ + 1)));
  for (int b = 0; b <= 2 * ny_; ++b) {
    const double y = std::min(b * half, width_m_);
    for (int a = 0; a <= 2 * nx_; ++a) {
      const double x = std::min(a * half, length_m_);
      const double g = slider.geometric_gap_m(x, y);
      raster[static_cast<std::size_t>(a + raster_nx * b)] = g;
      // The raster point belongs to the cells whose closed square holds it.
      for (int j = std::max(0, (b - 1) / 2); j <= std::min(ny_ - 1, b / 2); ++j)
        for (int i = std::max(0, (a - 1) / 2); i <= std::min(nx_ - 1, a / 2); ++i) {
          double& m = cell_min_gap_m_[static_cast<std::size_t>(i + nx_ * j)];
          m = std::min(m, g);
        }
    }
  }
  // The exact lowest depth over each cell (ramps, tapers and walls have their lowest point
  // at a corner of a piece of the cell, a polygon vertex among them).
  for (int j = 0; j < ny_; ++j)
    for (int i = 0; i < nx_; ++i) {
      double& m = cell_min_gap_m_[static_cast<std::size_t>(i + nx_ * j)];
      m = std::min(m, slider.min_geometric_gap_m(i * cell_m_, std::min((i + 1) * cell_m_, length_m_),
                                                 j * cell_m_, std::min((j + 1) * cell_m_, width_m_)));
    }
  // The smooth faces' quadratics from the raster (central differences, exact for a quadratic),
  // checked at two points off the raster.
  face_.assign(static_cast<std::size_t>(nx_ * ny_),
               {std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0, 0.0, 0.0, 0.0});
  constexpr double kQuadraticCheck_m = 1e-15;  // the raster's rounding is ~1e-21 m
  for (int j = 0; j < ny_; ++j)
    for (int i = 0; i < nx_; ++i) {
      const std::size_t c = static_cast<std::size_t>(i + nx_ * j);
      const double x0 = i * cell_m_, y0 = j * cell_m_;
      if (near_edge[c] || x0 < blend_m_ || y0 < blend_m_ || x0 + cell_m_ > length_m_ - blend_m_ ||
          y0 + cell_m_ > width_m_ - blend_m_)
        continue;
      const auto at = [&](int da, int db) {
        return raster[static_cast<std::size_t>(2 * i + 1 + da + raster_nx * (2 * j + 1 + db))];
      };
      FaceQuadratic q{at(0, 0),
                      (at(1, 0) - at(-1, 0)) / (2.0 * half),
                      (at(0, 1) - at(0, -1)) / (2.0 * half),
                      (at(1, 0) - 2.0 * at(0, 0) + at(-1, 0)) / (half * half),
                      (at(1, 1) - at(-1, 1) - at(1, -1) + at(-1, -1)) / (4.0 * half * half),
                      (at(0, 1) - 2.0 * at(0, 0) + at(0, -1)) / (half * half)};
      const auto quadratic = [&q](double dx, double dy) {
        return q.s_m + q.sx * dx + q.sy * dy +
               0.5 * (q.sxx * dx * dx + 2.0 * q.sxy * dx * dy + q.syy * dy * dy);
      };
      const double xc = x0 + half, yc = y0 + half;
      bool quadratic_face = true;
      for (const Eigen::Vector2d& d : {Eigen::Vector2d(-0.5 * half, -0.5 * half),
                                       Eigen::Vector2d(0.5 * half, 0.2 * half)})
        quadratic_face = quadratic_face &&
                         std::abs(slider.geometric_gap_m(xc + d.x(), yc + d.y()) -
                                  quadratic(d.x(), d.y())) <= kQuadraticCheck_m;
      if (quadratic_face) face_[c] = q;
    }
  // The asperity lattice: each cell clipped to the slider, at its centre.
  lattice_.resize(static_cast<std::size_t>(nx_ * ny_));
  const Eigen::Vector2d center = slider.center_m();
  for (int j = 0; j < ny_; ++j)
    for (int i = 0; i < nx_; ++i) {
      const double x0 = i * cell_m_, x1 = std::min((i + 1) * cell_m_, length_m_);
      const double y0 = j * cell_m_, y1 = std::min((j + 1) * cell_m_, width_m_);
      const double xc = 0.5 * (x0 + x1), yc = 0.5 * (y0 + y1);
      lattice_[static_cast<std::size_t>(i + nx_ * j)] = {
          surface_gap_m(xc, yc), xc - center.x(), yc - center.y(), (x1 - x0) * (y1 - y0)};
    }
  // The screening blocks.
  nbx_ = (nx_ + kBlockCells - 1) / kBlockCells;
  const int nby = (ny_ + kBlockCells - 1) / kBlockCells;
  for (int bj = 0; bj < nby; ++bj)
    for (int bi = 0; bi < nbx_; ++bi) {
      Block b{bi * kBlockCells, std::min((bi + 1) * kBlockCells, nx_), bj * kBlockCells,
              std::min((bj + 1) * kBlockCells, ny_), std::numeric_limits<double>::infinity(),
              0.0, 0.0, 0.0, 0.0};
      for_each_cell(b, [&](int c) {
        b.min_gap_m = std::min(b.min_gap_m, cell_min_gap_m_[static_cast<std::size_t>(c)]);
      });
      b.arm_x0_m = (b.i0 + 0.5) * cell_m_ - center.x();
      b.arm_x1_m = (b.i1 - 0.5) * cell_m_ - center.x();
      b.arm_y0_m = (b.j0 + 0.5) * cell_m_ - center.y();
      b.arm_y1_m = (b.j1 - 0.5) * cell_m_ - center.y();
      blocks_.push_back(b);
    }
}

// Below every cell bound of the block: the gap is affine in the arms, so its least value over
// the block's centres is at a corner of their range; the margin covers the two forms' rounding
// (1e-22 m at micrometre gaps; rounding is monotone, so the bound would hold without it).
double ContactSurface::block_bound_m(const Block& b, const Attitude& a) const {
  constexpr double kMargin_m = 1e-15;
  const double half = 0.5 * cell_m_;
  return b.min_gap_m + a.z_m - std::max(a.pitch_rad * b.arm_x0_m, a.pitch_rad * b.arm_x1_m) +
         std::min(a.roll_rad * b.arm_y0_m, a.roll_rad * b.arm_y1_m) -
         (std::abs(a.pitch_rad) + std::abs(a.roll_rad)) * half - kMargin_m;
}

std::vector<char> ContactSurface::open_blocks(const Attitude& a, double threshold) const {
  std::vector<char> open(blocks_.size(), 0);
  bool any = false;
  for (std::size_t k = 0; k < blocks_.size(); ++k) {
    open[k] = block_bound_m(blocks_[k], a) < threshold;
    any = any || open[k];
  }
  if (!any) open.clear();
  return open;
}

void ContactSurface::cells_below(const Attitude& a, double threshold,
                                 std::vector<int>& cells) const {
  cells.clear();
  const std::vector<char> open = open_blocks(a, threshold);
  if (open.empty()) return;
  // In the order of the cells (the asperity loads are summed in it).
  for (int j = 0; j < ny_; ++j)
    for (int bi = 0; bi < nbx_; ++bi) {
      const std::size_t k = static_cast<std::size_t>(bi + nbx_ * (j / kBlockCells));
      if (!open[k]) continue;
      for (int i = blocks_[k].i0; i < blocks_[k].i1; ++i)
        if (cell_bound_m(i + nx_ * j, a) < threshold) cells.push_back(i + nx_ * j);
    }
}

double ContactSurface::blend_drop_m(double x, double y) const {
  if (blend_m_ == 0.0) return 0.0;
  const double r = blend_m_;
  const double d0 = slider_.recess_depth_m(x, y);
  const auto arc = [r](double dist) {
    return dist >= r ? 0.0 : r - std::sqrt(std::max(r * r - (r - dist) * (r - dist), 0.0));
  };
  // The deepest removal among the edges near the point: min(d0 + b(dist), d_next).
  double depth = d0;
  // The outline: the distance to the rectangle inset by R (a sphere of radius R at a corner,
  // a cylinder along an edge).
  const auto inset = [r](double dist) { return std::max(r - std::max(dist, 0.0), 0.0); };
  const double ix = std::max(inset(x), inset(length_m_ - x));
  const double iy = std::max(inset(y), inset(width_m_ - y));
  const double to_inset = std::min(std::hypot(ix, iy), r);
  if (to_inset > 0.0) depth = std::max(depth, d0 + r - std::sqrt(r * r - to_inset * to_inset));
  const int i = std::clamp(static_cast<int>(x / cell_m_), 0, nx_ - 1);
  const int j = std::clamp(static_cast<int>(y / cell_m_), 0, ny_ - 1);
  const Eigen::Vector2d p(x, y);
  const auto inside = [&](const Eigen::Vector2d& q) {
    return q.x() >= 0.0 && q.x() <= length_m_ && q.y() >= 0.0 && q.y() <= width_m_;
  };
  for (int s : cell_segments_[static_cast<std::size_t>(i + nx_ * j)]) {
    const Segment& g = segments_[static_cast<std::size_t>(s)];
    const Eigen::Vector2d q = nearest_on_segment(p, g.a, g.b);
    const double dist = (q - p).norm();
    if (dist >= r) continue;
    // The depth just beyond the edge, away from the point (both sides when on it).
    double beyond = -std::numeric_limits<double>::infinity();
    const auto probe = [&](const Eigen::Vector2d& at) {
      if (inside(at)) beyond = std::max(beyond, slider_.recess_depth_m(at.x(), at.y()));
    };
    if (dist > kEdgeProbe_m) {
      probe(q + (q - p) / dist * kEdgeProbe_m);
    } else {
      const Eigen::Vector2d t = (g.b - g.a).normalized();
      const Eigen::Vector2d n(-t.y(), t.x());
      probe(q + n * 2.0 * kEdgeProbe_m);
      probe(q - n * 2.0 * kEdgeProbe_m);
    }
    if (beyond > d0 + kStepTolerance_m) depth = std::max(depth, std::min(d0 + arc(dist), beyond));
  }
  return depth - d0;
}

double ContactSurface::surface_gap_m(double x, double y) const {
  return slider_.geometric_gap_m(x, y) + blend_drop_m(x, y);
}

double ContactSurface::cell_bound_m(int c, const Attitude& a) const {
  const int i = c % nx_, j = c / nx_;
  const double xc = (i + 0.5) * cell_m_, yc = (j + 0.5) * cell_m_;
  const Eigen::Vector2d center = slider_.center_m();
  const double half = 0.5 * cell_m_;
  return gap_m(cell_min_gap_m_[static_cast<std::size_t>(c)], a, xc - center.x(),
               yc - center.y()) -
         (std::abs(a.pitch_rad) + std::abs(a.roll_rad)) * half;
}

double ContactSurface::smooth_cell_bound_m(int c, const Attitude& a) const {
  const FaceQuadratic& q = face_[static_cast<std::size_t>(c)];
  if (std::isnan(q.s_m)) return -std::numeric_limits<double>::infinity();
  const int i = c % nx_, j = c / nx_;
  const double h = 0.5 * cell_m_;
  const Eigen::Vector2d center = slider_.center_m();
  const double value = gap_m(q.s_m, a, (i + 0.5) * cell_m_ - center.x(),
                             (j + 0.5) * cell_m_ - center.y());
  constexpr double kRounding_m = 1e-15;  // of the centre value (gaps of ~1e-5 m)
  return value - (std::abs(q.sx - a.pitch_rad) + std::abs(q.sy + a.roll_rad)) * h +
         0.5 * (std::min(q.sxx, 0.0) + std::min(q.syy, 0.0)) * h * h -
         std::abs(q.sxy) * h * h - kRounding_m;
}

ContactSurface::LowestCell ContactSurface::lowest_cell(const Attitude& a) const {
  // The first cell (in index order) of the least bound. The block of the least bound first;
  // then a block whose bound is above the least found so far holds neither it nor a tie.
  std::vector<double> block_bound(blocks_.size());
  std::size_t first = 0;
  for (std::size_t k = 0; k < blocks_.size(); ++k) {
    block_bound[k] = block_bound_m(blocks_[k], a);
    if (block_bound[k] < block_bound[first]) first = k;
  }
  double lowest = std::numeric_limits<double>::infinity();
  int at = 0;
  const auto scan = [&](const Block& b) {
    for_each_cell(b, [&](int c) {
      const double v = cell_bound_m(c, a);
      if (v < lowest || (v == lowest && c < at)) {
        lowest = v;
        at = c;
      }
    });
  };
  scan(blocks_[first]);
  for (std::size_t k = 0; k < blocks_.size(); ++k)
    if (k != first && block_bound[k] <= lowest) scan(blocks_[k]);
  const Eigen::Vector2d center = slider_.center_m();
  return {lowest, (at % nx_ + 0.5) * cell_m_ - center.x(), (at / nx_ + 0.5) * cell_m_ - center.y()};
}

std::vector<ScreeningCluster> ContactSurface::clusters(const Attitude& a, double threshold) const {
  const int n = nx_ * ny_;
  std::vector<ScreeningCluster> out;
  const std::vector<char> open = open_blocks(a, threshold);
  if (open.empty()) return out;
  // Bounds in the open blocks; every other cell is at or above the threshold.
  std::vector<double> bound(static_cast<std::size_t>(n), std::numeric_limits<double>::infinity());
  bool any = false;
  for (std::size_t k = 0; k < blocks_.size(); ++k) {
    if (!open[k]) continue;
    for_each_cell(blocks_[k], [&](int c) {
      bound[static_cast<std::size_t>(c)] = cell_bound_m(c, a);
      any = any || bound[static_cast<std::size_t>(c)] < threshold;
    });
  }
  if (!any) return out;
  std::vector<char> seen(static_cast<std::size_t>(n), 0);
  std::vector<int> stack;
  for (int c = 0; c < n; ++c) {
    if (seen[static_cast<std::size_t>(c)] || !(bound[static_cast<std::size_t>(c)] < threshold)) continue;
    ScreeningCluster k{c % nx_, c % nx_, c / nx_, c / nx_, bound[static_cast<std::size_t>(c)]};
    seen[static_cast<std::size_t>(c)] = 1;
    stack.assign(1, c);
    while (!stack.empty()) {
      const int e = stack.back();
      stack.pop_back();
      const int i = e % nx_, j = e / nx_;
      k.i0 = std::min(k.i0, i);
      k.i1 = std::max(k.i1, i);
      k.j0 = std::min(k.j0, j);
      k.j1 = std::max(k.j1, j);
      k.lowest_bound_m = std::min(k.lowest_bound_m, bound[static_cast<std::size_t>(e)]);
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int ii = i + di, jj = j + dj;
          if (ii < 0 || jj < 0 || ii >= nx_ || jj >= ny_) continue;
          const int f = ii + nx_ * jj;
          if (seen[static_cast<std::size_t>(f)] || !(bound[static_cast<std::size_t>(f)] < threshold))
            continue;
          seen[static_cast<std::size_t>(f)] = 1;
          stack.push_back(f);
        }
    }
    out.push_back(k);
  }
  return out;
}

ContactPatchGeometry ContactSurface::patch(const ScreeningCluster& k) const {
  return patch(k, k.i0 * cell_m_, k.j0 * cell_m_, std::min((k.i1 + 1) * cell_m_, length_m_),
               std::min((k.j1 + 1) * cell_m_, width_m_));
}

ContactPatchGeometry ContactSurface::patch(const ScreeningCluster& k, double x0, double y0,
                                           double x1, double y1) const {
  if (!(x1 > x0) || !(y1 > y0))
    throw std::invalid_argument("ContactSurface::patch: an empty box");
  ContactPatchGeometry p;
  p.cluster = k;
  p.x0_m = x0;
  p.y0_m = y0;
  const int n = patch_elements_;
  p.grid = {n, n, (x1 - p.x0_m) / n, (y1 - p.y0_m) / n};
  const int size = p.grid.size();
  p.surface_gap_m.resize(static_cast<std::size_t>(size));
  p.arm_x_m.resize(static_cast<std::size_t>(size));
  p.arm_y_m.resize(static_cast<std::size_t>(size));
  const Eigen::Vector2d center = slider_.center_m();
  for (int e = 0; e < size; ++e) {
    const Eigen::Vector2d c = p.element_center_m(e);
    p.surface_gap_m[static_cast<std::size_t>(e)] = surface_gap_m(c.x(), c.y());
    p.arm_x_m[static_cast<std::size_t>(e)] = c.x() - center.x();
    p.arm_y_m[static_cast<std::size_t>(e)] = c.y() - center.y();
  }
  return p;
}

}  // namespace opshock
