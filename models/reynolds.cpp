#include "models/reynolds.hpp"

#include "core/parallel_chunks.hpp"
#include "models/bernoulli.hpp"
#include "models/flow_factor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace opshock {

namespace {

// The chunks of cells and grid rows the threads take as they become free (parallel_chunks).
constexpr int kCellChunk = 1024;  // cells
constexpr int kRowChunk = 4;      // grid rows

// The gap of the shear stress, h_T [m], and dh_T/dh.
struct FlowGap {
  double h;
  double dh;
};

// One side of a face: the half cell between a cell centre and the face, with the cell's
// pressure, Couette gap H_C and Poiseuille coefficient d = Q P C (and their derivatives; gap
// derivatives with respect to the cell's non-dimensional gap h / h_ref), frozen over the half
// cell, and the half cell's length.
struct Side {
  double p;
  double h;      // H_C
  double dh;     // dH_C / d(h / h_ref)
  double d;
  double dd_dp;
  double dd_dh;  // dd / d(h / h_ref)
  double distance;  // cell centre to face
};

struct FaceFlux {
  double m;  // flux in the +X (or +Y) direction per unit face length
  double dm_dp_left, dm_dp_right, dm_dh_left, dm_dh_right;
};

// The exponentially fitted (Scharfetter-Gummel) relation of a half cell of length delta with
// frozen coefficients, where the flux m = Lambda H P - d P' is constant:
//   m = alpha P_near_end - beta P_far_end (in the flow's +n direction from the first point
//   to the second), alpha = (d / delta) B(-s), beta = (d / delta) B(s), s = Lambda H delta / d.
// alpha - beta = Lambda H (Couette); d(alpha)/dd = d(beta)/dd = B(s) B(-s) / delta (no
// cancellation at |s| ~ 1e14, a floored gap in contact); d(alpha)/dH_C = -Lambda B'(-s),
// d(beta)/dH_C = Lambda B'(s), times dH_C/dH for the derivatives by the gap.
struct HalfCell {
  double alpha, beta, dab_dd, dalpha_dh, dbeta_dh;
};
// kDerivatives = false: alpha and beta only (a residual without its Jacobian).
template <bool kDerivatives>
HalfCell half_cell(const Side& side, double lambda) {
  const double inverse_distance = 1.0 / side.distance;
  const double e = side.d * inverse_distance;
  const double s = lambda * side.h / e;
  const BernoulliPair pair = bernoulli_pair(s);
  const BernoulliValue& bp = pair.plus;
  const BernoulliValue& bm = pair.minus;
  if constexpr (!kDerivatives) return {e * bm.b, e * bp.b, 0.0, 0.0, 0.0};
  return {e * bm.b, e * bp.b, bp.b * bm.b * inverse_distance, -lambda * bm.db_dz * side.dh,
          lambda * bp.db_dz * side.dh};
}

// The flux through a face between two half cells, exact for piecewise-constant coefficients
// (a recess step on the face): eliminating the face pressure P_f from
//   m = alpha_l P_l - beta_l P_f = alpha_r P_f - beta_r P_r
// gives m = (alpha_l alpha_r P_l - beta_l beta_r P_r) / (beta_l + alpha_r).
template <bool kDerivatives>
FaceFlux face_flux(const Side& l, const Side& r, double lambda) {
  const HalfCell hl = half_cell<kDerivatives>(l, lambda), hr = half_cell<kDerivatives>(r, lambda);
  const double den = hl.beta + hr.alpha;
  const double num = hl.alpha * hr.alpha * l.p - hl.beta * hr.beta * r.p;
  const double m = num / den;
  if constexpr (!kDerivatives) return FaceFlux{m, 0.0, 0.0, 0.0, 0.0};
  const double inverse_den = 1.0 / den;
  const double dm_dal = hr.alpha * l.p * inverse_den;
  const double dm_dbl = (-hr.beta * r.p - m) * inverse_den;
  const double dm_dar = (hl.alpha * l.p - m) * inverse_den;
  const double dm_dbr = -hl.beta * r.p * inverse_den;
  const double dm_ddl = (dm_dal + dm_dbl) * hl.dab_dd;
  const double dm_ddr = (dm_dar + dm_dbr) * hr.dab_dd;
  FaceFlux f;
  f.m = m;
  f.dm_dp_left = hl.alpha * hr.alpha * inverse_den + dm_ddl * l.dd_dp;
  f.dm_dp_right = -hl.beta * hr.beta * inverse_den + dm_ddr * r.dd_dp;
  f.dm_dh_left = dm_dal * hl.dalpha_dh + dm_dbl * hl.dbeta_dh + dm_ddl * l.dd_dh;
  f.dm_dh_right = dm_dar * hr.dalpha_dh + dm_dbr * hr.dbeta_dh + dm_ddr * r.dd_dh;
  return f;
}

// The flux through an edge of the slider, where P = 1: m = alpha P_l - beta (cell on the
// left of the edge) or m = alpha - beta P_r (cell on the right).
template <bool kDerivatives>
FaceFlux edge_flux(const Side& cell, double lambda, bool cell_on_left) {
  const HalfCell h = half_cell<kDerivatives>(cell, lambda);
  FaceFlux f{};
  if constexpr (!kDerivatives) {
    f.m = cell_on_left ? h.alpha * cell.p - h.beta : h.alpha - h.beta * cell.p;
    return f;
  }
  if (cell_on_left) {
    f.m = h.alpha * cell.p - h.beta;
    const double dm_dd = (cell.p - 1.0) * h.dab_dd;
    f.dm_dp_left = h.alpha + dm_dd * cell.dd_dp;
    f.dm_dh_left = cell.p * h.dalpha_dh - h.dbeta_dh + dm_dd * cell.dd_dh;
  } else {
    f.m = h.alpha - h.beta * cell.p;
    const double dm_dd = (1.0 - cell.p) * h.dab_dd;
    f.dm_dp_right = -h.beta + dm_dd * cell.dd_dp;
    f.dm_dh_right = h.dalpha_dh - cell.p * h.dbeta_dh + dm_dd * cell.dd_dh;
  }
  return f;
}

}  // namespace

// Per cell: P, the Couette gap H_C, the stored gap H_T (P H_T under the time derivative) and
// d = Q P C, with derivatives by the non-dimensional gap H = h / h_ref, and dH / d(attitude).
struct ReynoldsModel::CellCoefficients {
  double p, h, dh, hs, dhs, d, dd_dp, dd_dh;
  double dh_dz, dh_dpitch, dh_droll;  // of the non-dimensional gap H
};

ReynoldsModel::ReynoldsModel(const SliderGeometry& slider, TensorGrid grid,
                             const AirProperties& air, const DiskMotion& disk,
                             const ReynoldsOptions& options)
    : slider_(slider), grid_(std::move(grid)), air_(air), disk_(disk), options_(options),
      roughness_(options.roughness) {
  if (!(options_.reference_gap_m > 0.0) ||
      !(options_.min_pressure > 0.0 && options_.min_pressure < 1.0))
    throw std::invalid_argument(
        "ReynoldsOptions: reference_gap_m must be > 0, min_pressure in (0, 1)");
  if (!(air_.viscosity_Pa_s > 0.0) || !(air_.mean_free_path_m > 0.0) ||
      !(air_.ambient_pressure_Pa > 0.0))
    throw std::invalid_argument("AirProperties: viscosity, mean free path and pressure must be > 0");
  if (options_.threads < 1)
    throw std::invalid_argument("ReynoldsOptions: threads must be >= 1, not " +
                                std::to_string(options_.threads));

  const auto& params = slider_.params();
  length_m_ = params.length_m;
  h_ref_m_ = options_.reference_gap_m;
  const double pa = air_.ambient_pressure_Pa;
  inverse_knudsen_per_PH_ = std::sqrt(M_PI) * h_ref_m_ / (2.0 * air_.mean_free_path_m);
  sigma_s_ = 12.0 * air_.viscosity_Pa_s * length_m_ * length_m_ / (pa * h_ref_m_ * h_ref_m_);
  center_m_ = slider_.center_m();

  const int nx = grid_.nx(), ny = grid_.ny(), n = cells();
  const std::vector<double> depth = slider_.cell_depths_m(grid_);
  geometric_gap_m_.resize(n);
  arm_x_m_.resize(n);
  arm_y_m_.resize(n);
  load_gradient_.resize(3, n);
  const double lambda_per_velocity = 6.0 * air_.viscosity_Pa_s * length_m_ / (pa * h_ref_m_ * h_ref_m_);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int c = grid_.index(i, j);
      const double xc = grid_.x.centers[i], yc = grid_.y.centers[j];
      geometric_gap_m_[c] = depth[c] - slider_.profile_m(xc, yc);
      arm_x_m_[c] = xc - center_m_.x();
      arm_y_m_[c] = yc - center_m_.y();
      const double area = grid_.area(i, j);
      load_gradient_(0, c) = pa * area;
      load_gradient_(1, c) = -pa * area * arm_x_m_[c];
      load_gradient_(2, c) = pa * area * arm_y_m_[c];
      velocity_m_per_s_.push_back(disk_.velocity_m_per_s({xc, yc}, center_m_));
    }
  // The nodes' geometric gaps, for min_gap at every recorded step (the geometry's point
  // queries test every polygon).
  node_geometric_gap_m_.reserve(grid_.x.faces.size() * grid_.y.faces.size());
  for (double y : grid_.y.faces)
    for (double xx : grid_.x.faces) node_geometric_gap_m_.push_back(slider_.geometric_gap_m(xx, y));
  lambda_x_east_.resize(static_cast<std::size_t>((nx + 1) * ny));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const Eigen::Vector2d p(grid_.x.faces[i], grid_.y.centers[j]);
      lambda_x_east_[j * (nx + 1) + i] =
          lambda_per_velocity * disk_.velocity_m_per_s(p, center_m_).x();
    }
  lambda_y_north_.resize(static_cast<std::size_t>(nx * (ny + 1)));
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const Eigen::Vector2d p(grid_.x.centers[i], grid_.y.faces[j]);
      lambda_y_north_[j * nx + i] = lambda_per_velocity * disk_.velocity_m_per_s(p, center_m_).y();
    }
  // Each cell's row holds its own pressure, its neighbours' and the three attitude columns.
  jacobian_row_start_.assign(static_cast<std::size_t>(ny) + 1, 0);
  for (int j = 0; j < ny; ++j) {
    const int neighbours_across = (j > 0 ? 1 : 0) + (j < ny - 1 ? 1 : 0);
    const int row_entries = nx * (1 + neighbours_across + 3) + 2 * (nx - 1);
    jacobian_row_start_[static_cast<std::size_t>(j) + 1] =
        jacobian_row_start_[static_cast<std::size_t>(j)] + static_cast<std::size_t>(row_entries);
  }
}

JacobianEntries ReynoldsModel::jacobian_entries(const Offsets& at) const {
  const int nx = grid_.nx(), ny = grid_.ny();
  JacobianEntries e;
  e.reserve(static_cast<std::size_t>(cells()) * 8);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int row = at.pressure + grid_.index(i, j);
      e.emplace_back(row, row);
      if (i > 0) e.emplace_back(row, row - 1);
      if (i < nx - 1) e.emplace_back(row, row + 1);
      if (j > 0) e.emplace_back(row, row - nx);
      if (j < ny - 1) e.emplace_back(row, row + nx);
      for (int k = 0; k < 3; ++k) e.emplace_back(row, at.attitude + k);
    }
  return e;
}

void ReynoldsModel::cell_coefficients(const Eigen::VectorXd& x, const Offsets& at,
                                      std::vector<CellCoefficients>& out) const {
  const int n = cells();
  out.resize(static_cast<std::size_t>(n));
  const double z = x[at.attitude], pitch = x[at.attitude + 1], roll = x[at.attitude + 2];
  parallel_chunks(options_.threads, n, kCellChunk, [&](int first, int end) {
    for (int c = first; c < end; ++c) {
      const double h_m = gap_m(geometric_gap_m_[c], z, pitch, roll, arm_x_m_[c], arm_y_m_[c]);
      const RoughnessFlow f = roughness_.at(h_m);
      CellCoefficients& k = out[static_cast<std::size_t>(c)];
      k.p = x[at.pressure + c];
      k.h = f.couette_gap_m / h_ref_m_;
      k.dh = f.dcouette_gap;
      k.hs = f.mean_gap_m / h_ref_m_;
      k.dhs = f.dmean_gap;
      const double dH_dh = 1.0 / h_ref_m_;
      k.dh_dz = dH_dh;
      k.dh_dpitch = -dH_dh * arm_x_m_[c];
      k.dh_droll = dH_dh * arm_y_m_[c];
      const double cond = f.conductance_m3 / (h_ref_m_ * h_ref_m_ * h_ref_m_);
      const double dcond = f.dconductance_m2 / (h_ref_m_ * h_ref_m_);
      const double d0 = inverse_knudsen_per_PH_;
      const FlowFactor q = poiseuille_flow_factor(air_.slip_model, d0 * k.p * k.hs);
      k.d = q.q * k.p * cond;
      k.dd_dp = q.dq_dD * d0 * k.hs * k.p * cond + q.q * cond;
      k.dd_dh = q.dq_dD * d0 * k.p * k.dhs * k.p * cond + q.q * k.p * dcond;
    }
  });
}

void ReynoldsModel::evaluate(const Eigen::VectorXd& x, const Offsets& at,
                             const ReynoldsTimeTerm* time, Eigen::VectorXd& residual,
                             std::vector<double>* jacobian_values) const {
  if (jacobian_values)
    evaluate_rows<true>(x, at, time, residual, jacobian_values);
  else
    evaluate_rows<false>(x, at, time, residual, nullptr);
}

namespace {

// Stencil positions of a row's neighbours.
enum StencilPosition { kSelf = 0, kWest = 1, kEast = 2, kSouth = 3, kNorth = 4 };

// One cell's row being summed: its residual and, with kJacobian, its derivatives by the
// pressures and gaps of its stencil.
template <bool kJacobian>
struct CellSum {
  double residual = 0.0;
  double dp[5] = {0, 0, 0, 0, 0};  // d(residual)/d(P) of self, W, E, S, N
  double dh[5] = {0, 0, 0, 0, 0};  // d(residual)/d(H) of self, W, E, S, N

  // Adds a face's flux f (from its left cell to its right one) times the face length, for the
  // face's left cell (the flux leaves it: +). `neighbour`: the right side is a cell, at stencil
  // position `dir`; else the slider's edge, whose side carries this cell's gap.
  void add_leaving(const FaceFlux& f, double length, bool neighbour, int dir) {
    residual += f.m * length;
    if constexpr (kJacobian) {
      dp[kSelf] += f.dm_dp_left * length;
      dh[kSelf] += f.dm_dh_left * length;
      if (neighbour) {
        dp[dir] += f.dm_dp_right * length;
        dh[dir] += f.dm_dh_right * length;
      } else {
        dh[kSelf] += f.dm_dh_right * length;
      }
    }
  }
  // The same for the face's right cell (the flux enters it: -).
  void add_entering(const FaceFlux& f, double length, bool neighbour, int dir) {
    residual -= f.m * length;
    if constexpr (kJacobian) {
      dp[kSelf] -= f.dm_dp_right * length;
      dh[kSelf] -= f.dm_dh_right * length;
      if (neighbour) {
        dp[dir] -= f.dm_dp_left * length;
        dh[dir] -= f.dm_dh_left * length;
      } else {
        dh[kSelf] -= f.dm_dh_left * length;
      }
    }
  }
};

}  // namespace

template <bool kJacobian>
void ReynoldsModel::evaluate_rows(const Eigen::VectorXd& x, const Offsets& at,
                                  const ReynoldsTimeTerm* time, Eigen::VectorXd& residual,
                                  std::vector<double>* jacobian_values) const {
  std::vector<CellCoefficients> cc;
  cell_coefficients(x, at, cc);
  std::vector<FaceFlux> y_faces;
  y_face_fluxes<kJacobian>(cc, y_faces);
  const ReynoldsTimeTerm* storage_term = time && time->history_per_s ? time : nullptr;
  double* values = nullptr;
  if constexpr (kJacobian) {
    jacobian_values->resize(jacobian_row_start_.back());
    values = jacobian_values->data();
  }
  parallel_chunks(options_.threads, grid_.ny(), kRowChunk, [&](int first, int end) {
    for (int j = first; j < end; ++j)
      sum_grid_row<kJacobian>(j, cc, y_faces, storage_term, at.pressure, residual, values);
  });
}

template <bool kJacobian>
auto ReynoldsModel::flux_between(const std::vector<CellCoefficients>& cc, int left, int right,
                                 double half_l, double half_r, double lambda) const {
  auto side_of = [&](int c, double distance) {
    const CellCoefficients& k = cc[static_cast<std::size_t>(c)];
    return Side{k.p, k.h, k.dh, k.d, k.dd_dp, k.dd_dh, distance};
  };
  if (left < 0) return edge_flux<kJacobian>(side_of(right, half_r), lambda, false);
  if (right < 0) return edge_flux<kJacobian>(side_of(left, half_l), lambda, true);
  return face_flux<kJacobian>(side_of(left, half_l), side_of(right, half_r), lambda);
}

template <bool kJacobian, class Faces>
void ReynoldsModel::y_face_fluxes(const std::vector<CellCoefficients>& cc, Faces& faces) const {
  const int nx = grid_.nx(), ny = grid_.ny();
  const double inv_l = 1.0 / length_m_;
  faces.resize(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny + 1));
  parallel_chunks(options_.threads, ny + 1, kRowChunk, [&](int first, int end) {
    for (int j = first; j < end; ++j) {
      for (int i = 0; i < nx; ++i) {
        const int left = j > 0 ? grid_.index(i, j - 1) : -1;
        const int right = j < ny ? grid_.index(i, j) : -1;
        const double half_l = j > 0 ? 0.5 * grid_.y.widths[j - 1] * inv_l : 0.0;
        const double half_r = j < ny ? 0.5 * grid_.y.widths[j] * inv_l : 0.0;
        faces[static_cast<std::size_t>(j * nx + i)] =
            flux_between<kJacobian>(cc, left, right, half_l, half_r, lambda_y_north_[j * nx + i]);
      }
    }
  });
}

template <bool kJacobian, class Faces>
void ReynoldsModel::sum_grid_row(int j, const std::vector<CellCoefficients>& cc,
                                 const Faces& y_faces,
                                 const ReynoldsTimeTerm* time, int pressure,
                                 Eigen::VectorXd& residual, double* values) const {
  const int nx = grid_.nx(), ny = grid_.ny();
  const double inv_l = 1.0 / length_m_;
  const double x_face_length = grid_.y.widths[j] * inv_l;  // x faces (normal +X): dY
  // The x face i of this row, between cells i - 1 and i (-1 beyond the edges).
  auto x_face = [&](int i) {
    const int left = i > 0 ? grid_.index(i - 1, j) : -1;
    const int right = i < nx ? grid_.index(i, j) : -1;
    const double half_l = i > 0 ? 0.5 * grid_.x.widths[i - 1] * inv_l : 0.0;
    const double half_r = i < nx ? 0.5 * grid_.x.widths[i] * inv_l : 0.0;
    return flux_between<kJacobian>(cc, left, right, half_l, half_r,
                                   lambda_x_east_[j * (nx + 1) + i]);
  };
  std::size_t w = kJacobian ? jacobian_row_start_[static_cast<std::size_t>(j)] : 0;
  FaceFlux west = x_face(0);
  for (int i = 0; i < nx; ++i) {
    const int c = grid_.index(i, j);
    const FaceFlux east = x_face(i + 1);
    const double y_face_length = grid_.x.widths[i] * inv_l;  // y faces (normal +Y): dX
    CellSum<kJacobian> sum;
    sum.add_entering(west, x_face_length, i > 0, kWest);
    sum.add_leaving(east, x_face_length, i < nx - 1, kEast);
    sum.add_entering(y_faces[static_cast<std::size_t>(j * nx + i)], y_face_length, j > 0,
                     kSouth);
    sum.add_leaving(y_faces[static_cast<std::size_t>((j + 1) * nx + i)], y_face_length,
                    j < ny - 1, kNorth);
    const CellCoefficients& k = cc[static_cast<std::size_t>(c)];
    if (time) {
      // sigma_t A (c0 P H_T + history), A the non-dimensional cell area.
      const double area = grid_.area(i, j) * inv_l * inv_l;
      const double coef = sigma_s_ * area;
      sum.residual += coef * (time->c0_per_s * k.p * k.hs + (*time->history_per_s)[c]);
      if constexpr (kJacobian) {
        sum.dp[kSelf] += coef * time->c0_per_s * k.hs;
        sum.dh[kSelf] += coef * time->c0_per_s * k.p * k.dhs;
      }
    }
    residual[pressure + c] = sum.residual;
    if constexpr (kJacobian) {
      // Self, W, E, S, N pressures, then z, pitch, roll, each attitude derivative summing
      // dR/dH_k dH_k/da over the stencil cells k.
      const int nb[5] = {c, i > 0 ? c - 1 : -1, i < nx - 1 ? c + 1 : -1, j > 0 ? c - nx : -1,
                         j < ny - 1 ? c + nx : -1};
      double da[3] = {0, 0, 0};
      for (int s = 0; s < 5; ++s) {
        if (nb[s] < 0) continue;
        values[w++] = sum.dp[s];
        const CellCoefficients& ks = cc[static_cast<std::size_t>(nb[s])];
        da[0] += sum.dh[s] * ks.dh_dz;
        da[1] += sum.dh[s] * ks.dh_dpitch;
        da[2] += sum.dh[s] * ks.dh_droll;
      }
      for (double d : da) values[w++] = d;
    }
    west = east;
  }
}

Eigen::VectorXd ReynoldsModel::storage(const Eigen::VectorXd& x, const Offsets& at) const {
  std::vector<CellCoefficients> cc;
  cell_coefficients(x, at, cc);
  Eigen::VectorXd s(cells());
  for (int c = 0; c < cells(); ++c) s[c] = cc[static_cast<std::size_t>(c)].p * cc[static_cast<std::size_t>(c)].hs;
  return s;
}

AirBearingLoads ReynoldsModel::loads(const Eigen::VectorXd& x, const Offsets& at,
                                     AirBearingLoadJacobian* jacobian) const {
  const int n = cells(), nx = grid_.nx(), ny = grid_.ny();
  AirBearingLoads total;
  for (int c = 0; c < n; ++c) {
    const double dp = x[at.pressure + c] - 1.0;
    const double f = load_gradient_(0, c) * dp;
    total.force_N += f;
    (f > 0.0 ? total.positive_force_N : total.negative_force_N) += f;
    total.pitch_moment_Nm += load_gradient_(1, c) * dp;
    total.roll_moment_Nm += load_gradient_(2, c) * dp;
  }
  if (jacobian) {
    jacobian->d_pressure = load_gradient_;
    jacobian->d_attitude.setZero();
  }
  if (!options_.shear_moments) return total;

  // Shear forces and their derivatives with respect to P (dense rows) and the attitude.
  const double pa = air_.ambient_pressure_Pa, mu = air_.viscosity_Pa_s;
  const double lambda = air_.mean_free_path_m;
  const bool slip = air_.slip_model != SlipModel::kContinuum;
  const double z = x[at.attitude], pitch = x[at.attitude + 1], roll = x[at.attitude + 2];
  const bool derivatives = jacobian != nullptr;
  Eigen::Matrix<double, 2, Eigen::Dynamic> df_dp =
      Eigen::Matrix<double, 2, Eigen::Dynamic>::Zero(2, derivatives ? n : 0);
  Eigen::Matrix<double, 2, 3> df_da = Eigen::Matrix<double, 2, 3>::Zero();
  double fx = 0.0, fy = 0.0;
  auto p_at = [&](int c) { return x[at.pressure + c]; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int c = grid_.index(i, j);
      const double area = grid_.area(i, j);
      const double h_raw = gap_m(geometric_gap_m_[c], z, pitch, roll, arm_x_m_[c], arm_y_m_[c]);
      const RoughnessFlow f = roughness_.at(h_raw);
      const FlowGap g{f.mean_gap_m, f.dmean_gap};
      const double dh_da[3] = {g.dh, -g.dh * arm_x_m_[c], g.dh * arm_y_m_[c]};
      const double pc = p_at(c);
      // Couette: mu U / (h + 2 lambda / P), lambda_local = lambda / P.
      const double slip_len = slip ? 2.0 * lambda / pc : 0.0;
      const double den = g.h + slip_len;
      const double dden_dp = slip ? -2.0 * lambda / (pc * pc) : 0.0;
      const Eigen::Vector2d u = velocity_m_per_s_[static_cast<std::size_t>(c)];
      for (int k = 0; k < 2; ++k) {
        const double tau = mu * u[k] / den;
        (k == 0 ? fx : fy) += tau * area;
        if (!derivatives) continue;
        df_dp(k, c) += -tau / den * dden_dp * area;
        for (int a = 0; a < 3; ++a) df_da(k, a) += -tau / den * dh_da[a] * area;
      }
      // Poiseuille: -(h / 2) dp/dx_k, central difference between the neighbours (or edges).
      for (int k = 0; k < 2; ++k) {
        const Grid1D& gr = k == 0 ? grid_.x : grid_.y;
        const int idx = k == 0 ? i : j, count = k == 0 ? nx : ny;
        const int stride = k == 0 ? 1 : nx;
        const bool has_lo = idx > 0, has_hi = idx < count - 1;
        const double x_lo = has_lo ? gr.centers[idx - 1] : gr.faces[idx];
        const double x_hi = has_hi ? gr.centers[idx + 1] : gr.faces[idx + 1];
        const double p_lo = has_lo ? p_at(c - stride) : 1.0;
        const double p_hi = has_hi ? p_at(c + stride) : 1.0;
        const double dpdx = pa * (p_hi - p_lo) / (x_hi - x_lo);
        const double tau = -0.5 * g.h * dpdx;
        (k == 0 ? fx : fy) += tau * area;
        if (!derivatives) continue;
        const double dtau_dphi = -0.5 * g.h * pa / (x_hi - x_lo) * area;
        if (has_hi) df_dp(k, c + stride) += dtau_dphi;
        if (has_lo) df_dp(k, c - stride) -= dtau_dphi;
        for (int a = 0; a < 3; ++a) df_da(k, a) += -0.5 * dpdx * dh_da[a] * area;
      }
    }
  const double t = slider_.params().thickness_m;
  total.shear_force_x_N = fx;
  total.shear_force_y_N = fy;
  total.shear_pitch_moment_Nm = -t * fx;
  total.shear_roll_moment_Nm = t * fy;
  total.pitch_moment_Nm += total.shear_pitch_moment_Nm;
  total.roll_moment_Nm += total.shear_roll_moment_Nm;
  if (jacobian) {
    jacobian->d_pressure.row(1) += -t * df_dp.row(0);
    jacobian->d_pressure.row(2) += t * df_dp.row(1);
    jacobian->d_attitude.row(1) += -t * df_da.row(0);
    jacobian->d_attitude.row(2) += t * df_da.row(1);
  }
  return total;
}

Eigen::VectorXd ReynoldsModel::cell_gaps_m(const Attitude& a) const {
  Eigen::VectorXd g(cells());
  for (int c = 0; c < cells(); ++c)
    g[c] = gap_m(geometric_gap_m_[c], a, arm_x_m_[c], arm_y_m_[c]);
  return g;
}

double ReynoldsModel::gap_at_m(double x_m, double y_m, const Attitude& a) const {
  return gap_m(slider_.geometric_gap_m(x_m, y_m), a, x_m - center_m_.x(), y_m - center_m_.y());
}

ReynoldsModel::MinGap ReynoldsModel::min_gap(const Attitude& a) const {
  const Eigen::Vector2d np = slider_.nominal_point_m();
  MinGap best{gap_at_m(np.x(), np.y(), a), np.x(), np.y()};
  std::size_t k = 0;
  for (double y : grid_.y.faces)
    for (double xx : grid_.x.faces) {
      const double g =
          gap_m(node_geometric_gap_m_[k++], a, xx - center_m_.x(), y - center_m_.y());
      if (g < best.gap_m) best = {g, xx, y};
    }
  return best;
}

Eigen::VectorXd ReynoldsModel::cell_pressures_Pa(const Eigen::VectorXd& x, const Offsets& at) const {
  return x.segment(at.pressure, cells()) * air_.ambient_pressure_Pa;
}

bool ReynoldsModel::project(Eigen::VectorXd& x, const Offsets& at) const {
  bool changed = false;
  for (int c = 0; c < cells(); ++c)
    if (x[at.pressure + c] < options_.min_pressure) {
      x[at.pressure + c] = options_.min_pressure;
      changed = true;
    }
  return changed;
}

Eigen::VectorXd ReynoldsModel::residual_scale() const {
  // The flux through a face of the cell at H = 1, P = 1: Couette Lambda plus the Poiseuille
  // flux of a unit pressure difference across the cell (which rules at small Lambda).
  const double lambda = 6.0 * air_.viscosity_Pa_s * disk_.omega_rad_per_s() * disk_.radius_m *
                        length_m_ / (air_.ambient_pressure_Pa * h_ref_m_ * h_ref_m_);
  Eigen::VectorXd s(cells());
  for (int j = 0; j < grid_.ny(); ++j)
    for (int i = 0; i < grid_.nx(); ++i)
      s[grid_.index(i, j)] =
          (lambda + length_m_ / grid_.x.widths[i]) * grid_.y.widths[j] / length_m_;
  return s;
}

}  // namespace opshock
