#include "models/head_disk_contact.hpp"

#include "core/option_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace opshock {

namespace {

// The normal density is integrated over +/- this many standard deviations
// (exp(-8^2 / 2) = 1.3e-14 of the peak).
constexpr double kSummitSpanStd = 8.0;

void require(bool ok, const char* field, double value, const char* rule) {
  require_option(ok, "ContactParams", field, value, rule);
}

// The damping factor g(q) = f + clip_b(q - f) of the header, C1, >= f, and dg/dq.
double clip(double q, double b, double f, double* d_dq) {
  const double s = q - f;
  if (s >= b) {
    *d_dq = 1.0;
    return q;
  }
  if (s <= -b) {
    *d_dq = 0.0;
    return f;
  }
  *d_dq = (s + b) / (2.0 * b);
  return f + (s + b) * (s + b) / (4.0 * b);
}

// Gauss-Legendre points of the calibration's integral over the clip's blend (a smooth, positive
// integrand over a fraction of the phase plane: exact to rounding).
constexpr int kBlendQuadraturePoints = 48;

// The phase-plane integral of the calibration impact (header):
//   F(c, e) = integral_{-e}^{1} V / g(1 + c V) dV,
// over the pieces of g: where q = 1 + c V >= f + b, g = q and, in closed form,
//   int V / (1 + c V) dV = V / c - ln(1 + c V) / c^2   (the series sum (-c)^n V^(n+2) / (n+2) for
//   small c V, free of cancellation);
// where |q - f| < b, g = f + (q - f + b)^2 / (4 b) >= f > 0 is smooth: Gauss-Legendre;
// below q = f - b, g = f: int V / f dV = V^2 / (2 f).
double phase_integral(double c, double b, double f, double e) {
  const double lo = -e, hi = 1.0;
  double sum = 0.0;
  const double inf = std::numeric_limits<double>::infinity();
  // The g = q piece: V in [max(lo, v_blend), hi].
  const double v_blend = c > 0.0 ? (f + b - 1.0) / c : -inf;
  const double v_floor = c > 0.0 ? (f - b - 1.0) / c : -inf;
  const double a = std::max(lo, v_blend);
  if (c * std::max(std::abs(a), std::abs(hi)) < 0.1) {
    double term_hi = hi * hi, term_a = a * a;  // V^(n+2), n = 0
    double coef = 1.0;                         // (-c)^n
    for (int n = 0; n < 40; ++n) {
      sum += coef * (term_hi - term_a) / (n + 2.0);
      term_hi *= hi;
      term_a *= a;
      coef *= -c;
    }
  } else {
    sum += (hi - a) / c - (std::log1p(c * hi) - std::log1p(c * a)) / (c * c);
  }
  // The blend piece: V in [max(lo, v_floor), v_blend].
  if (lo < v_blend) {
    static const QuadratureRule rule = gauss_legendre_unit(kBlendQuadraturePoints);
    const double v0 = std::max(lo, v_floor), span = v_blend - v0;
    for (std::size_t k = 0; k < rule.nodes.size(); ++k) {
      const double v = v0 + span * rule.nodes[k];
      double dg;
      sum += span * rule.weights[k] * v / clip(1.0 + c * v, b, f, &dg);
    }
  }
  // The floor piece: V in [lo, v_floor].
  if (lo < v_floor) sum += (v_floor * v_floor - lo * lo) / (2.0 * f);
  return sum;
}

// The rigid gaps of a patch's elements at attitude a [m].
Eigen::VectorXd element_gaps(const ContactPatchGeometry& g, const Attitude& a) {
  Eigen::VectorXd h(g.grid.size());
  for (int e = 0; e < g.grid.size(); ++e) {
    const std::size_t u = static_cast<std::size_t>(e);
    h[e] = gap_m(g.surface_gap_m[u], a, g.arm_x_m[u], g.arm_y_m[u]);
  }
  return h;
}

// Root of a decreasing f on [lo, hi], f(lo) > 0 > f(hi) (f(hi) may be -inf): regula falsi
// with the Illinois modification, bisecting while an end value is infinite; stops when |f|
// is at the round-off of F (~1) or the bracket at 1e-15 of its end.
template <class F>
double decreasing_root(F&& f, double lo, double hi, double f_lo, double f_hi) {
  constexpr double kValueTolerance = 1e-15;
  int last_side = 0;
  double x = 0.5 * (lo + hi);
  for (int it = 0; it < 400 && hi - lo > 1e-15 * hi; ++it) {
    x = std::isfinite(f_hi) ? (lo * f_hi - hi * f_lo) / (f_hi - f_lo) : 0.5 * (lo + hi);
    if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
    const double fx = f(x);
    if (std::abs(fx) <= kValueTolerance) return x;
    if (fx > 0.0) {
      lo = x;
      f_lo = fx;
      if (last_side == 1) f_hi *= 0.5;
      last_side = 1;
    } else {
      hi = x;
      f_hi = fx;
      if (last_side == -1) f_lo *= 0.5;
      last_side = -1;
    }
  }
  return x;
}

}  // namespace

void ContactParams::validate() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  require(positive(summit_height_std_m), "summit_height_std_m", summit_height_std_m, "> 0");
  require(positive(summit_density_per_m2), "summit_density_per_m2", summit_density_per_m2, "> 0");
  require(positive(summit_radius_m), "summit_radius_m", summit_radius_m, "> 0");
  require(positive(composite_modulus_Pa), "composite_modulus_Pa", composite_modulus_Pa, "> 0");
  require(std::isfinite(glide_height_m) && glide_height_m >= 0.0, "glide_height_m",
          glide_height_m, ">= 0");
  require(std::isfinite(coefficient_of_restitution) && coefficient_of_restitution > 0.0 &&
              coefficient_of_restitution <= 1.0,
          "coefficient_of_restitution", coefficient_of_restitution, "in (0, 1]");
  require(positive(hardness_Pa), "hardness_Pa", hardness_Pa, "> 0");
  require(std::isfinite(edge_blend_radius_m) && edge_blend_radius_m >= 0.0,
          "edge_blend_radius_m", edge_blend_radius_m, ">= 0");
  require(patch_elements >= 4 && patch_elements <= 64, "patch_elements", patch_elements,
          "in [4, 64]");
  require(screening_cells >= 8 && screening_cells <= 4096, "screening_cells", screening_cells,
          "in [8, 4096]");
  require(std::isfinite(damping_clip_width) && damping_clip_width > 0.0 &&
              damping_clip_width <= 0.5,
          "damping_clip_width", damping_clip_width, "in (0, 0.5] (g(1) = 1 needs b < 1)");
  require(std::isfinite(damping_floor) && damping_floor > 0.0 &&
              damping_floor + damping_clip_width <= 0.5,
          "damping_floor", damping_floor, "> 0 with damping_floor + damping_clip_width <= 0.5");
  require(positive(min_impact_speed_m_per_s), "min_impact_speed_m_per_s",
          min_impact_speed_m_per_s, "> 0");
  require(quadrature_points >= 8 && quadrature_points <= 256, "quadrature_points",
          quadrature_points, "in [8, 256]");
}

namespace {
void check_clip(const char* who, double b, double f) {
  if (!(b > 0.0 && b <= 0.5) || !(f > 0.0 && f + b <= 0.5))
    throw std::invalid_argument(std::string(who) + ": needs a clip width in (0, 0.5] and a "
                                "floor > 0 with floor + width <= 0.5, got " +
                                std::to_string(b) + ", " + std::to_string(f));
}
}  // namespace

double hunt_crossley_restitution(double c, double b, double f) {
  check_clip("hunt_crossley_restitution", b, f);
  if (!(c >= 0.0 && std::isfinite(c)))
    throw std::invalid_argument("hunt_crossley_restitution: needs c >= 0, got " +
                                std::to_string(c));
  if (c == 0.0) return 1.0;
  // F(c, e) falls in e (dF/de = -e / g(1 - c e)) from F(c, 0) > 0 to F(c, 1) < 0.
  auto fe = [&](double e) { return phase_integral(c, b, f, e); };
  return decreasing_root(fe, 0.0, 1.0, fe(0.0), fe(1.0));
}

double hunt_crossley_damping_for_restitution(double e, double b, double f) {
  check_clip("hunt_crossley_damping_for_restitution", b, f);
  if (!(e > 0.0 && e <= 1.0))
    throw std::invalid_argument("hunt_crossley_damping_for_restitution: restitution must be in "
                                "(0, 1], got " + std::to_string(e));
  if (e == 1.0) return 0.0;
  // F(c, e) falls in c (dF/dc = -int V^2 g' / g^2 dV) from F(0, e) = (1 - e^2) / 2 > 0 towards
  // -e^2 / (2 f) as c grows (the exit half of the phase plane on the floor).
  auto fc = [&](double c) { return phase_integral(c, b, f, e); };
  double hi = 1.0;
  while (fc(hi) > 0.0 && hi < 1e12) hi *= 4.0;
  return decreasing_root(fc, 0.0, hi, fc(0.0), fc(hi));
}

ContactLaw::ContactLaw(const ContactParams& params) : params_(params) {
  params_.validate();
  const double sigma = params_.summit_height_std_m;
  const double phi_glide = 0.5 * std::erfc(-params_.glide_height_m / (sigma * std::sqrt(2.0)));
  asperity_constant_ = (4.0 / 3.0) * params_.summit_density_per_m2 *
                       params_.composite_modulus_Pa * std::sqrt(params_.summit_radius_m) /
                       (sigma * std::sqrt(2.0 * M_PI) * phi_glide);
  asperity_onset_m_ = std::min(params_.glide_height_m, kSummitSpanStd * sigma);
  asperity_floor_m_ = -kSummitSpanStd * sigma;
  damping_coefficient_ = hunt_crossley_damping_for_restitution(
      params_.coefficient_of_restitution, params_.damping_clip_width, params_.damping_floor);
  rule_ = gauss_legendre_unit(params_.quadrature_points);
  at_mean_plane_ = asperity(0.0);
}

ContactLaw::Asperity ContactLaw::asperity_on_slider(double h) const {
  if (h >= 0.0) return asperity(h);
  const Asperity& at0 = at_mean_plane_;
  const double w = params_.summit_height_std_m;
  const double e = std::exp(h / w);
  return {at0.pressure_Pa - at0.dp_dgap_Pa_per_m * w * (1.0 - e), at0.dp_dgap_Pa_per_m * e};
}

ContactLaw::Asperity ContactLaw::asperity(double h) const {
  if (h >= asperity_onset_m_) return {0.0, 0.0};
  // s = h + u^2 over s in [max(h, floor), onset]: u in [u_lo, u_hi].
  const double u_lo = std::sqrt(std::max(asperity_floor_m_ - h, 0.0));
  const double u_hi = std::sqrt(asperity_onset_m_ - h);
  const double span = u_hi - u_lo;
  const double inv_two_var = 0.5 / (params_.summit_height_std_m * params_.summit_height_std_m);
  // p = K * int 2 u^4 n(h + u^2) du, dp/dh = -3 K int u^2 n(h + u^2) du, n = exp(-s^2/2sigma^2).
  double i4 = 0.0, i2 = 0.0;
  for (std::size_t q = 0; q < rule_.nodes.size(); ++q) {
    const double u = u_lo + span * rule_.nodes[q];
    const double s = h + u * u;
    const double w = rule_.weights[q] * std::exp(-s * s * inv_two_var);
    const double u2 = u * u;
    i2 += w * u2;
    i4 += w * u2 * u2;
  }
  return {asperity_constant_ * 2.0 * span * i4, -asperity_constant_ * 3.0 * span * i2};
}

ContactLaw::Damping ContactLaw::damping(double h_rate, double v_impact) const {
  const bool floored = !(v_impact > params_.min_impact_speed_m_per_s);
  const double v = floored ? params_.min_impact_speed_m_per_s : v_impact;
  const double alpha = damping_coefficient_ / v;
  double dg;
  const double g = clip(1.0 - alpha * h_rate, params_.damping_clip_width, params_.damping_floor, &dg);
  // d alpha / dv = -alpha / v.
  return {g, -alpha * dg, floored ? 0.0 : dg * h_rate * alpha / v};
}

// The patches met so far: their geometry, influence tables and last active sets, least
// recently used dropped beyond kCapacity.
struct HeadDiskContact::CachedPatch {
  ContactPatchGeometry geometry;
  std::unique_ptr<ElasticPatchSolver> solver;  // built at the first interpenetration
  ElasticPatchSolver::Solution last;  // the last solve (warm start, reusable factor)
  bool solved = false;
  // The rigid gaps `last` solved, and its pressures' attitude derivative (0 x 0 until asked):
  // an evaluation at the same gaps (the same attitude: a residual, then its Jacobian; every
  // pressure column of a finite-difference check) reuses them instead of solving again.
  Eigen::VectorXd last_gap_m;
  Eigen::MatrixXd last_dp;
  Eigen::MatrixXd gap_gradient;  // elements x 3: dh / d(z, pitch, roll)
  double x1_m = 0.0, y1_m = 0.0;  // the box's far corner (the key, with x0, y0)
  std::uint64_t last_use = 0;
};

struct HeadDiskContact::PatchCache {
  static constexpr std::size_t kCapacity = 256;
  std::vector<std::unique_ptr<CachedPatch>> entries;
  std::uint64_t clock = 0;
  std::vector<int> cells;  // the asperity lattice's cells below the onset (scratch)
};

HeadDiskContact::HeadDiskContact(const ContactParams& params, const ReynoldsModel& reynolds)
    : HeadDiskContact(params, reynolds.slider()) {}

HeadDiskContact::HeadDiskContact(const ContactParams& params, const SliderGeometry& slider)
    : law_(params),
      surface_(slider, params.edge_blend_radius_m, params.screening_cells, params.patch_elements),
      cache_(std::make_unique<PatchCache>()) {}

HeadDiskContact::~HeadDiskContact() = default;

HeadDiskContact::CachedPatch& HeadDiskContact::cached(const ScreeningCluster& k) const {
  const double cell = surface_.screening_cell_m();
  const SliderGeometryParams& sp = surface_.slider().params();
  return cached(k, k.i0 * cell, k.j0 * cell, std::min((k.i1 + 1) * cell, sp.length_m),
                std::min((k.j1 + 1) * cell, sp.width_m));
}

HeadDiskContact::CachedPatch& HeadDiskContact::cached(const ScreeningCluster& k, double x0,
                                                      double y0, double x1, double y1) const {
  PatchCache& c = *cache_;
  ++c.clock;
  for (auto& e : c.entries) {
    const ContactPatchGeometry& g = e->geometry;
    if (g.x0_m == x0 && g.y0_m == y0 && e->x1_m == x1 && e->y1_m == y1) {
      e->last_use = c.clock;
      return *e;
    }
  }
  auto entry = std::make_unique<CachedPatch>();
  entry->geometry = surface_.patch(k, x0, y0, x1, y1);
  entry->x1_m = x1;
  entry->y1_m = y1;
  const int n = entry->geometry.grid.size();
  entry->gap_gradient.resize(n, 3);
  for (int e = 0; e < n; ++e)
    entry->gap_gradient.row(e) = gap_attitude_gradient(entry->geometry.arm_x_m[static_cast<std::size_t>(e)],
                                                       entry->geometry.arm_y_m[static_cast<std::size_t>(e)])
                                     .transpose();
  entry->last_use = c.clock;
  if (c.entries.size() >= PatchCache::kCapacity) {
    auto oldest = std::min_element(c.entries.begin(), c.entries.end(), [](const auto& x, const auto& y) {
      return x->last_use < y->last_use;
    });
    *oldest = std::move(entry);
    return **oldest;
  }
  c.entries.push_back(std::move(entry));
  return *c.entries.back();
}

HeadDiskContact::CachedPatch& HeadDiskContact::refine(const ScreeningCluster& k,
                                                      CachedPatch* refined, const Attitude& a,
                                                      Eigen::VectorXd& h,
                                                      LowestGap& lowest) const {
  // From the cluster's box, refine to the box of the interpenetrating elements (one element of
  // margin, snapped to the elements) while that is at most half as wide or long.
  for (int level = 0; level < kMaxRefinements && h.minCoeff() < 0.0; ++level) {
    const ContactPatchGeometry& g = refined->geometry;
    int i0 = g.grid.nx, i1 = -1, j0 = g.grid.ny, j1 = -1;
    for (int e = 0; e < g.grid.size(); ++e)
      if (h[e] < 0.0) {
        i0 = std::min(i0, e % g.grid.nx);
        i1 = std::max(i1, e % g.grid.nx);
        j0 = std::min(j0, e / g.grid.nx);
        j1 = std::max(j1, e / g.grid.nx);
      }
    i0 = std::max(i0 - 1, 0);
    j0 = std::max(j0 - 1, 0);
    i1 = std::min(i1 + 1, g.grid.nx - 1);
    j1 = std::min(j1 + 1, g.grid.ny - 1);
    if (2 * (i1 - i0 + 1) > g.grid.nx && 2 * (j1 - j0 + 1) > g.grid.ny) break;
    CachedPatch* finer =
        &cached(k, g.x0_m + i0 * g.grid.dx_m, g.y0_m + j0 * g.grid.dy_m,
                i1 + 1 == g.grid.nx ? refined->x1_m : g.x0_m + (i1 + 1) * g.grid.dx_m,
                j1 + 1 == g.grid.ny ? refined->y1_m : g.y0_m + (j1 + 1) * g.grid.dy_m);
    Eigen::VectorXd finer_h = element_gaps(finer->geometry, a);
    lowest.add(finer->geometry, finer_h);
    // A contact smaller than the finer elements' spacing may fall between their centres.
    if (!(finer_h.minCoeff() < 0.0)) break;
    refined = finer;
    h = std::move(finer_h);
  }
  return *refined;
}

void HeadDiskContact::LowestGap::add(const ContactPatchGeometry& g, const Eigen::VectorXd& h) {
  for (int e = 0; e < g.grid.size(); ++e)
    if (h[e] < gap_m) {
      gap_m = h[e];
      point_m = g.element_center_m(e);
    }
}

int HeadDiskContact::holding_box(const CachedPatch& cluster_patch, const Eigen::VectorXd& h,
                                 const std::vector<KeptBox>& boxes,
                                 const std::vector<char>& used) {
  const ContactPatchGeometry& g = cluster_patch.geometry;
  for (std::size_t b = 0; b < boxes.size(); ++b) {
    if (used[b]) continue;
    const KeptBox& box = boxes[b];
    bool holds = box.x0_m <= cluster_patch.x1_m && box.x1_m >= g.x0_m &&
                 box.y0_m <= cluster_patch.y1_m && box.y1_m >= g.y0_m;
    for (int e = 0; e < g.grid.size() && holds; ++e) {
      if (!(h[e] < 0.0)) continue;
      const Eigen::Vector2d c = g.element_center_m(e);
      holds = c.x() >= box.x0_m && c.x() <= box.x1_m && c.y() >= box.y0_m && c.y() <= box.y1_m;
    }
    if (holds) return static_cast<int>(b);
  }
  return -1;
}

double HeadDiskContact::recorded_impact_speed(const CachedPatch& cluster_patch,
                                              const std::vector<KeptBox>& boxes) {
  const ContactPatchGeometry& g = cluster_patch.geometry;
  double speed = 0.0;
  for (const KeptBox& box : boxes)
    if (box.x0_m <= cluster_patch.x1_m && box.x1_m >= g.x0_m && box.y0_m <= cluster_patch.y1_m &&
        box.y1_m >= g.y0_m)
      speed = std::max(speed, box.impact_speed_m_per_s);
  return speed;
}

double HeadDiskContact::fastest_approach_m_per_s(const CachedPatch& patch, const Eigen::VectorXd& h,
                                                 const Eigen::Vector3d& w,
                                                 Eigen::Vector3d* d_rate) {
  double fastest = -std::numeric_limits<double>::infinity();
  for (int e = 0; e < h.size(); ++e) {
    if (!(h[e] < 0.0)) continue;
    const double approach = -patch.gap_gradient.row(e).dot(w);
    if (approach > fastest) {
      fastest = approach;
      if (d_rate) *d_rate = -patch.gap_gradient.row(e).transpose();
    }
  }
  return fastest;
}

void HeadDiskContact::add_asperity_loads(const Attitude& a, Loads& out,
                                         Eigen::Matrix3d* d_attitude) const {
  const double onset = law_.asperity_onset_gap_m();
  std::vector<int>& cells = cache_->cells;
  surface_.cells_below(a, onset, cells);
  for (int c : cells) {
    const ContactSurface::LatticeCell& cell = surface_.lattice_cell(c);
    const double h = gap_m(cell.surface_gap_m, a, cell.arm_x_m, cell.arm_y_m);
    if (!(h < onset)) continue;
    const ContactLaw::Asperity p = law_.asperity_on_slider(h);
    const Eigen::Vector3d dh = gap_attitude_gradient(cell.arm_x_m, cell.arm_y_m);
    out.asperity += cell.area_m2 * p.pressure_Pa * dh;
    out.max_asperity_pressure_Pa = std::max(out.max_asperity_pressure_Pa, p.pressure_Pa);
    if (d_attitude) *d_attitude += (cell.area_m2 * p.dp_dgap_Pa_per_m) * dh * dh.transpose();
  }
}

HeadDiskContact::ImpactPatch HeadDiskContact::impact_patch(const ScreeningCluster& k,
                                                           const Attitude& a,
                                                           const ContactHistory& history,
                                                           std::vector<char>& used_boxes,
                                                           LowestGap& lowest) const {
  ImpactPatch impact{&cached(k), Eigen::VectorXd(), 0.0};
  impact.gap_m = element_gaps(impact.patch->geometry, a);
  lowest.add(impact.patch->geometry, impact.gap_m);
  impact.recorded_speed_m_per_s = std::max(history.impact_speed_m_per_s,
                                           recorded_impact_speed(*impact.patch, history.boxes));
  // A box kept from the last accepted step that holds every interpenetrating element of the
  // cluster's patch: within a step the discretization then stays put and the loads smooth.
  const int b = holding_box(*impact.patch, impact.gap_m, history.boxes, used_boxes);
  if (b < 0) {
    impact.patch = &refine(k, impact.patch, a, impact.gap_m, lowest);
    return impact;
  }
  used_boxes[static_cast<std::size_t>(b)] = 1;
  const KeptBox& box = history.boxes[static_cast<std::size_t>(b)];
  impact.patch = &cached(k, box.x0_m, box.y0_m, box.x1_m, box.y1_m);
  impact.gap_m = element_gaps(impact.patch->geometry, a);
  lowest.add(impact.patch->geometry, impact.gap_m);
  return impact;
}

HeadDiskContact::CachedPatch* HeadDiskContact::onset_patch(const ScreeningCluster& k,
                                                           const Attitude& a, Eigen::VectorXd& h,
                                                           LowestGap& lowest) const {
  const SurfaceGap low = lowest_surface_gap(a, k, 0.0);
  if (!(low.gap_m < 0.0)) return nullptr;
  CachedPatch& cluster_patch = cached(k);
  const ContactPatchGeometry& c = cluster_patch.geometry;
  const int n = c.grid.nx;
  // Elements of 3 / n of the cluster patch's; the box shifted within the cluster's so that the
  // lowest point is the centre of element i: x0 = p - (i + 1/2) e, x0 >= lo, x0 + n e <= hi
  // (a point within half an element of the cluster's edge: element 0's, its box half an
  // element past the edge; every centre stays inside).
  const auto corner = [n](double p, double lo, double hi, double e) {
    const double i_lo = std::ceil(n - 0.5 - (hi - p) / e);
    const double i_hi = std::floor((p - lo) / e - 0.5);
    double i = std::max(std::min(std::floor(0.5 * n), i_hi), i_lo);
    i = std::clamp(i, 0.0, n - 1.0);
    return p - (i + 0.5) * e;
  };
  const double ex = 3.0 * c.grid.dx_m / n, ey = 3.0 * c.grid.dy_m / n;
  const double x0 = corner(low.point_m.x(), c.x0_m, cluster_patch.x1_m, ex);
  const double y0 = corner(low.point_m.y(), c.y0_m, cluster_patch.y1_m, ey);
  CachedPatch* onset = &cached(k, x0, y0, x0 + n * ex, y0 + n * ey);
  h = element_gaps(onset->geometry, a);
  lowest.add(onset->geometry, h);
  if (!(h.minCoeff() < 0.0)) return nullptr;  // the lowest point within rounding of the disk
  return &refine(k, onset, a, h, lowest);
}

HeadDiskContact::ImpactSpeed HeadDiskContact::impact_speed(const ImpactPatch& impact,
                                                           const Eigen::Vector3d& w) {
  // The largest of the recorded speed and the current approach of the fastest interpenetrating
  // element (no speed recorded yet, a stale one of an earlier, slower approach, or another part
  // of the slider coming down faster than the lowest point did), so that no element's factor
  // exceeds 1 + c while it approaches.
  ImpactSpeed v;
  const double now = fastest_approach_m_per_s(*impact.patch, impact.gap_m, w, &v.d_rate);
  v.from_rate = !(impact.recorded_speed_m_per_s >= now);
  v.speed_m_per_s = v.from_rate ? now : impact.recorded_speed_m_per_s;
  return v;
}

const ElasticPatchSolver::Solution& HeadDiskContact::solve_patch(CachedPatch& patch,
                                                                 const Eigen::VectorXd& h) const {
  if (!patch.solver)
    patch.solver = std::make_unique<ElasticPatchSolver>(
        patch.geometry.grid,
        ElasticPlasticPair{law_.params().composite_modulus_Pa, law_.params().hardness_Pa});
  if (!(patch.solved && patch.last_gap_m.size() == h.size() && patch.last_gap_m == h)) {
    patch.last = patch.solver->solve(h, patch.solved ? &patch.last : nullptr);
    patch.solved = true;
    patch.last_gap_m = h;
    patch.last_dp.resize(0, 0);
  }
  return patch.last;
}

const Eigen::MatrixXd& HeadDiskContact::pressure_derivative(CachedPatch& patch) const {
  if (patch.last_dp.size() == 0)
    patch.last_dp = patch.solver->pressure_derivative(patch.last, patch.gap_gradient);
  return patch.last_dp;
}

void HeadDiskContact::add_impact_loads(const CachedPatch& patch, const Eigen::VectorXd& h,
                                       const ElasticPatchSolver::Solution& s,
                                       const Eigen::Vector3d& w, const ImpactSpeed& speed,
                                       Loads& out, Eigen::Matrix3d* d_attitude,
                                       Eigen::Matrix3d* d_rate) const {
  const ContactPatchGeometry& g = patch.geometry;
  const double area = g.grid.element_area_m2();
  for (int e = 0; e < g.grid.size(); ++e) {
    if (-h[e] > out.max_penetration_m) {
      out.max_penetration_m = -h[e];
      out.penetration_point_m = g.element_center_m(e);
    }
    const double p = s.pressure_Pa[e];
    if (!(p > 0.0)) continue;
    const Eigen::Vector3d dh = patch.gap_gradient.row(e).transpose();
    const ContactLaw::Damping damping = law_.damping(dh.dot(w), speed.speed_m_per_s);
    const double pd = p * damping.factor;
    out.impact += area * pd * dh;
    out.max_impact_pressure_Pa = std::max(out.max_impact_pressure_Pa, p);
    out.contact_area_m2 += area;
    ++out.elements_in_contact;
    if (s.state[static_cast<std::size_t>(e)] == ElasticPatchSolver::ElementState::kPlastic)
      ++out.plastic_elements;
    if (d_attitude) *d_attitude += (area * damping.factor) * dh * patch.last_dp.row(e);
    if (d_rate) {
      *d_rate += (area * p * damping.dfactor_drate) * dh * dh.transpose();
      if (speed.from_rate)
        *d_rate += (area * p * damping.dfactor_dspeed) * dh * speed.d_rate.transpose();
    }
  }
}

void HeadDiskContact::add_impact_energy(CachedPatch& patch, const Eigen::VectorXd& h,
                                        const ElasticPatchSolver::Solution& s,
                                        const Eigen::Vector3d& w, const ImpactSpeed& speed,
                                        Energy& energy) const {
  const double area = patch.geometry.grid.element_area_m2();
  const double hardness = law_.params().hardness_Pa;
  // dp/dt on the elastic set (zero elsewhere), from the pressure's attitude derivative.
  const Eigen::VectorXd dp_dt = pressure_derivative(patch) * w;
  double elastic_J = 0.0, plastic_J = 0.0, undamped_W = 0.0, elastic_W = 0.0, damping_W = 0.0;
  for (int e = 0; e < h.size(); ++e) {
    elastic_W += h[e] * dp_dt[e];
    const double p = s.pressure_Pa[e];
    if (!(p > 0.0)) continue;
    const double h_rate = patch.gap_gradient.row(e).dot(w);
    const double g = law_.damping(h_rate, speed.speed_m_per_s).factor;
    elastic_J += p * (s.deformed_gap_m[e] - h[e]);
    if (s.state[static_cast<std::size_t>(e)] == ElasticPatchSolver::ElementState::kPlastic)
      plastic_J -= s.deformed_gap_m[e];
    undamped_W += p * h_rate;
    damping_W += p * (g - 1.0) * h_rate;
  }
  energy.elastic_J += 0.5 * area * elastic_J;
  energy.plastic_J += area * hardness * plastic_J;
  energy.elastic_power_W += area * elastic_W;
  energy.plastic_power_W += area * (undamped_W - elastic_W);
  energy.damping_power_W += area * damping_W;
}

HeadDiskContact::Loads HeadDiskContact::loads(const Attitude& a, const Attitude& a_rate,
                                              const ContactHistory& history,
                                              Eigen::Matrix3d* d_attitude,
                                              Eigen::Matrix3d* d_rate, Energy* energy) const {
  Loads out;
  if (d_attitude) d_attitude->setZero();
  if (d_rate) d_rate->setZero();
  if (energy) *energy = Energy{};
  // Asperity patches: the cells below the asperity onset (GW is smooth in the gap, so their
  // elements may be coarse); impact patches: the cells that may interpenetrate, a tighter box
  // and finer elements where the slider is lowest.
  const std::vector<ScreeningCluster> near =
      surface_.clusters(a, std::max(law_.asperity_onset_gap_m(), 0.0));
  out.patches = static_cast<int>(near.size());
  if (near.empty()) return out;
  const Eigen::Vector3d w(a_rate.z_m, a_rate.pitch_rad, a_rate.roll_rad);
  // The near patches' elements locate the lowest point; the asperity pressure acts on the
  // fixed lattice of the screening cells (a cluster's patch moves and changes its elements
  // when a cell joins it, and the pressure, steep in the gap, with them).
  LowestGap lowest;
  for (const ScreeningCluster& k : near) {
    const ContactPatchGeometry& g = cached(k).geometry;
    lowest.add(g, element_gaps(g, a));
  }
  add_asperity_loads(a, out, d_attitude);
  if (energy) energy->asperity_power_W = out.asperity.dot(w);
  std::vector<char> used_boxes(history.boxes.size(), 0);
  for (const ScreeningCluster& k : surface_.clusters(a, 0.0)) {
    ImpactPatch impact = impact_patch(k, a, history, used_boxes, lowest);
    if (!(impact.gap_m.minCoeff() < 0.0)) {
      CachedPatch* onset = onset_patch(k, a, impact.gap_m, lowest);
      if (!onset) continue;
      impact.patch = onset;
    }
    const ImpactSpeed speed = impact_speed(impact, w);
    CachedPatch& patch = *impact.patch;
    out.impact_boxes_m.emplace_back(patch.geometry.x0_m, patch.geometry.y0_m, patch.x1_m,
                                    patch.y1_m);
    const ElasticPatchSolver::Solution& s = solve_patch(patch, impact.gap_m);
    out.converged = out.converged && s.converged;
    if (d_attitude) pressure_derivative(patch);
    add_impact_loads(patch, impact.gap_m, s, w, speed, out, d_attitude, d_rate);
    if (energy) add_impact_energy(patch, impact.gap_m, s, w, speed, *energy);
  }
  out.min_gap_m = lowest.gap_m;
  out.min_gap_point_m = lowest.point_m;
  out.asperity_force_N = out.asperity[0];
  out.impact_force_N = out.impact[0];
  return out;
}

HeadDiskContact::Loads HeadDiskContact::loads(const Attitude& a, Eigen::Matrix3d* d_attitude) const {
  return loads(a, Attitude{}, ContactHistory{}, d_attitude, nullptr);
}

double HeadDiskContact::approach_speed_m_per_s(const Attitude& a, const Attitude& rate) const {
  const ContactSurface::LowestCell low = surface_.lowest_cell(a);
  return -gap_rate_m_per_s(rate, low.arm_x_m, low.arm_y_m);
}

namespace {

// The outline blend's depth phi(d) = R - sqrt(R^2 - d^2) at distance d [m] inside the outline
// inset by R = r_m, d clipped to R.
double blend_depth_m(double r_m, double d) {
  d = std::min(d, r_m);
  return r_m - std::sqrt(r_m * r_m - d * d);
}

// min over u in [u0, u1] of -slope u + phi(inset(u)), inset(u) = max(R - u, u - (E - R), 0),
// E = extent [m] the slider's length or width, R = r_m.
double least_edge_m(double r_m, double slope, double extent, double u0, double u1) {
  const double shift = r_m * std::abs(slope) / std::sqrt(1.0 + slope * slope);
  double u = slope > 0.0   ? extent - r_m + shift
             : slope < 0.0 ? r_m - shift
                           : std::clamp(0.5 * (u0 + u1), r_m, extent - r_m);
  u = std::clamp(u, u0, u1);
  return -slope * u + blend_depth_m(r_m, std::max({r_m - u, u - (extent - r_m), 0.0}));
}

}  // namespace

HeadDiskContact::SurfaceGap HeadDiskContact::search_screening_cell(const Attitude& a,
                                                                   int c) const {
  const Eigen::Vector2d center = surface_.slider().center_m();
  const double length = surface_.slider().params().length_m;
  const double width = surface_.slider().params().width_m;
  const double cell = surface_.screening_cell_m();
  const int nx = surface_.screening_nx();
  const double x0 = (c % nx) * cell, y0 = (c / nx) * cell;
  const double x1 = std::min(x0 + cell, length), y1 = std::min(y0 + cell, width);
  double hx = 0.25 * (x1 - x0), hy = 0.25 * (y1 - y0);
  SurfaceGap local{std::numeric_limits<double>::infinity(), Eigen::Vector2d::Zero()};
  const auto try_point = [&](double x, double y) {
    x = std::clamp(x, x0, x1);
    y = std::clamp(y, y0, y1);
    const double g = gap_m(surface_.surface_gap_m(x, y), a, x - center.x(), y - center.y());
    if (g < local.gap_m) local = {g, {x, y}};
  };
  for (int j = 0; j <= 4; ++j)
    for (int i = 0; i <= 4; ++i) try_point(x0 + i * hx, y0 + j * hy);
  while (std::max(hx, hy) > kSurfaceGapResolution_m) {
    hx *= 0.5;
    hy *= 0.5;
    const Eigen::Vector2d p = local.point_m;
    for (int j = -1; j <= 1; ++j)
      for (int i = -1; i <= 1; ++i)
        if (i != 0 || j != 0) try_point(p.x() + i * hx, p.y() + j * hy);
  }
  return local;
}

// The blend removes at least the outline's arc phi(d) = R - sqrt(R^2 - d^2), d = hypot(i_x, i_y)
// the distance to the outline inset by R (ContactSurface: the recesses' blends only remove
// more), so over the cell's box
//   gap >= s_min + z + [-pitch (x - x_c)] + [roll (y - y_c)] + max(phi(i_x), phi(i_y)),
// s_min the sharp surface's least gap over the cell (from cell_bound_m). Each bracket plus phi
// of its own coordinate is convex in that coordinate alone (a line plus a convex function of a
// convex one), least at its unconstrained minimizer clamped to the box, so the larger of the
// two pairings is a bound that does not tie the rounded outline's cells with the lowest point.
double HeadDiskContact::blended_cell_bound_m(const Attitude& a, int c) const {
  const Eigen::Vector2d center = surface_.slider().center_m();
  const double length = surface_.slider().params().length_m;
  const double width = surface_.slider().params().width_m;
  const double cell = surface_.screening_cell_m();
  const int nx = surface_.screening_nx();
  const double r = surface_.edge_blend_radius_m();
  const int i = c % nx, j = c / nx;
  const double x0 = i * cell, y0 = j * cell;
  const double x1 = std::min(x0 + cell, length), y1 = std::min(y0 + cell, width);
  const double xc = (i + 0.5) * cell, yc = (j + 0.5) * cell;
  // s_min + z, recovered from cell_bound_m's plane at the cell centre less its rise.
  const double base = surface_.cell_bound_m(c, a) +
                      (std::abs(a.pitch_rad) + std::abs(a.roll_rad)) * 0.5 * cell -
                      gap_m(0.0, a, xc - center.x(), yc - center.y()) + a.z_m;
  // The plane's parts in x and y as -slope u + const.
  const double px = a.pitch_rad, cx = a.pitch_rad * center.x();
  const double py = -a.roll_rad, cy = -a.roll_rad * center.y();
  const double line_x = std::min(-px * x0, -px * x1) + cx;
  const double line_y = std::min(-py * y0, -py * y1) + cy;
  const double with_x = least_edge_m(r, px, length, x0, x1) + cx + line_y;
  const double with_y = line_x + least_edge_m(r, py, width, y0, y1) + cy;
  constexpr double kRounding_m = 1e-15;  // of the recovered s_min + z (gaps of ~1e-5 m)
  return std::max(base + std::max(with_x, with_y) - kRounding_m,
                  surface_.smooth_cell_bound_m(c, a));
}

void HeadDiskContact::search_cells(const Attitude& a, const std::vector<int>& cells,
                                   double slack_m, SurfaceGap& best) const {
  std::vector<std::pair<double, int>> order;
  order.reserve(cells.size());
  for (int c : cells) order.emplace_back(blended_cell_bound_m(a, c), c);
  std::sort(order.begin(), order.end());
  for (const auto& [bound, c] : order) {
    if (!(bound < best.gap_m - slack_m)) break;
    const SurfaceGap local = search_screening_cell(a, c);
    if (local.gap_m < best.gap_m) best = local;
  }
}

HeadDiskContact::SurfaceGap HeadDiskContact::lowest_surface_gap(const Attitude& a) const {
  const double cell = surface_.screening_cell_m();
  const double r = surface_.edge_blend_radius_m();
  SurfaceGap best{std::numeric_limits<double>::infinity(), Eigen::Vector2d::Zero()};
  // The cells whose sharp bound is below a threshold, searched by their bound, lowest first,
  // while it is below the least gap found. A cell left out has a bound at least the threshold,
  // so once the least gap is below the threshold it is the slider's; otherwise the threshold
  // rises to it and the cells not yet searched are. The first threshold: the lowest sharp
  // bound plus the outline blend's lift of a tilted edge (R times the tilt) and a cell's rise.
  const double tilt = std::abs(a.pitch_rad) + std::abs(a.roll_rad);
  double threshold = surface_.lowest_bound_m(a) + (r + cell) * tilt + kSurfaceGapResolution_m;
  std::vector<int> cells, fresh;
  std::vector<char> searched(static_cast<std::size_t>(surface_.screening_nx() *
                                                      surface_.screening_ny()), 0);
  for (;;) {
    surface_.cells_below(a, threshold, cells);
    fresh.clear();
    for (int c : cells)
      if (!searched[static_cast<std::size_t>(c)]) {
        searched[static_cast<std::size_t>(c)] = 1;
        fresh.push_back(c);
      }
    search_cells(a, fresh, kSurfaceGapPruning_m, best);
    if (best.gap_m <= threshold) break;
    threshold = best.gap_m;
  }
  return best;
}

HeadDiskContact::SurfaceGap HeadDiskContact::lowest_surface_gap(const Attitude& a,
                                                                const ScreeningCluster& k,
                                                                double below_m) const {
  SurfaceGap best{below_m, Eigen::Vector2d::Constant(Loads::kNaN)};
  const int nx = surface_.screening_nx();
  std::vector<int> cells;
  for (int j = k.j0; j <= k.j1; ++j)
    for (int i = k.i0; i <= k.i1; ++i) cells.push_back(i + nx * j);
  search_cells(a, cells, 0.0, best);
  return best;
}

std::vector<double> ContactHistory::to_memory() const {
  std::vector<double> memory{impact_speed_m_per_s};
  for (const KeptBox& b : boxes)
    memory.insert(memory.end(), {b.x0_m, b.y0_m, b.x1_m, b.y1_m, b.impact_speed_m_per_s});
  return memory;
}

ContactHistory ContactHistory::from_memory(const std::vector<double>& memory) {
  constexpr std::size_t kValuesPerBox = 5;
  if (memory.empty() || (memory.size() - 1) % kValuesPerBox != 0)
    throw std::invalid_argument("ContactHistory: a memory of " + std::to_string(memory.size()) +
                                " values; 1 + " + std::to_string(kValuesPerBox) +
                                " k (impact speed, k boxes) expected");
  ContactHistory history;
  history.impact_speed_m_per_s = memory[0];
  for (std::size_t b = 1; b < memory.size(); b += kValuesPerBox)
    history.boxes.push_back(
        {memory[b], memory[b + 1], memory[b + 2], memory[b + 3], memory[b + 4]});
  return history;
}

ContactHistory HeadDiskContact::accepted_history(const Attitude& a, const Attitude& a_rate,
                                                 const ContactHistory& previous) const {
  ContactHistory next;
  next.impact_speed_m_per_s = previous.impact_speed_m_per_s;
  const double lowest_bound = surface_.lowest_bound_m(a);
  const double approach = approach_speed_m_per_s(a, a_rate);
  if (lowest_bound >= std::max(law_.asperity_onset_gap_m(), 0.0) ||
      (lowest_bound >= 0.0 && approach < 0.0)) {
    next.impact_speed_m_per_s = 0.0;  // clear of the disk, or out of it and leaving: over
  } else if (next.impact_speed_m_per_s == 0.0 && approach > 0.0) {
    next.impact_speed_m_per_s = std::max(approach, law_.params().min_impact_speed_m_per_s);
  }
  // The impact patches' boxes at this state, widened by a tenth of their size on each side
  // (within the cluster's box) for the contact to grow into during the next step, each with
  // the fastest approach its contact has shown at an accepted state (the kept boxes over the
  // cluster's box carry it from step to step).
  const Eigen::Vector3d w(a_rate.z_m, a_rate.pitch_rad, a_rate.roll_rad);
  LowestGap unused;
  for (const ScreeningCluster& k : surface_.clusters(a, 0.0)) {
    CachedPatch* parent = &cached(k);
    Eigen::VectorXd h = element_gaps(parent->geometry, a);
    const double cx0 = parent->geometry.x0_m, cy0 = parent->geometry.y0_m;
    const double cx1 = parent->x1_m, cy1 = parent->y1_m;
    const double recorded = recorded_impact_speed(*parent, previous.boxes);
    const CachedPatch* chosen = nullptr;
    if (h.minCoeff() < 0.0) {
      chosen = &refine(k, parent, a, h, unused);
    } else {
      chosen = onset_patch(k, a, h, unused);
      if (!chosen) continue;
    }
    const CachedPatch& p = *chosen;
    const double speed = std::max(recorded, fastest_approach_m_per_s(p, h, w, nullptr));
    const double wx = kKeptBoxWidening * (p.x1_m - p.geometry.x0_m);
    const double wy = kKeptBoxWidening * (p.y1_m - p.geometry.y0_m);
    next.boxes.push_back({std::max(p.geometry.x0_m - wx, cx0), std::max(p.geometry.y0_m - wy, cy0),
                          std::min(p.x1_m + wx, cx1), std::min(p.y1_m + wy, cy1),
                          std::max(speed, 0.0)});
  }
  return next;
}

}  // namespace opshock
