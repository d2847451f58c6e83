#include "models/annular_plate.hpp"

#include "core/quadrature.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace opshock {
namespace {

[[noreturn]] void bad_field(const std::string& field, double value, const std::string& rule) {
  std::ostringstream os;
  os.precision(17);
  os << "AnnularPlateParams." << field << " = " << value << " " << rule;
  throw std::invalid_argument(os.str());
}

void check_n(int n, const char* where) {
  if (n < 0)
    throw std::invalid_argument(std::string("AnnularPlate::") + where +
                                ": nodal-diameter count n = " + std::to_string(n) +
                                " must be >= 0");
}

// Hermite cubic shape functions on an element of length len at xi in [0, 1], DOF order
// (w_a, w'_a, w_b, w'_b); derivatives with respect to r.
struct Hermite {
  Eigen::Vector4d n, dn, ddn;
  Hermite(double xi, double len) {
    const double x2 = xi * xi, x3 = x2 * xi;
    n << 1.0 - 3.0 * x2 + 2.0 * x3, len * (xi - 2.0 * x2 + x3), 3.0 * x2 - 2.0 * x3,
        len * (x3 - x2);
    dn << (-6.0 * xi + 6.0 * x2) / len, 1.0 - 4.0 * xi + 3.0 * x2, (6.0 * xi - 6.0 * x2) / len,
        3.0 * x2 - 2.0 * xi;
    ddn << (-6.0 + 12.0 * xi) / (len * len), (-4.0 + 6.0 * xi) / len,
        (6.0 - 12.0 * xi) / (len * len), (6.0 * xi - 2.0) / len;
  }
};

}  // namespace

void validate(const AnnularPlateParams& p) {
  auto positive = [](const char* field, double v) {
    if (!(std::isfinite(v) && v > 0.0)) bad_field(field, v, "must be finite and > 0");
  };
  positive("clamp_radius_m", p.clamp_radius_m);
  positive("outer_radius_m", p.outer_radius_m);
  if (!(p.outer_radius_m > p.clamp_radius_m))
    bad_field("outer_radius_m", p.outer_radius_m,
              "must be greater than clamp_radius_m = " + std::to_string(p.clamp_radius_m));
  positive("thickness_m", p.thickness_m);
  positive("youngs_modulus_Pa", p.youngs_modulus_Pa);
  if (!(p.poisson_ratio > -1.0 && p.poisson_ratio < 0.5))
    bad_field("poisson_ratio", p.poisson_ratio, "must lie in (-1, 0.5)");
  positive("density_kg_per_m3", p.density_kg_per_m3);
  if (p.elements < 1) bad_field("elements", p.elements, "must be >= 1");
}

AnnularPlate::AnnularPlate(const AnnularPlateParams& params) : params_(params) {
  validate(params_);
  const int e = params_.elements;
  node_radii_.resize(static_cast<size_t>(e) + 1);
  const double span = params_.outer_radius_m - params_.clamp_radius_m;
  for (int i = 0; i <= e; ++i)
    node_radii_[static_cast<size_t>(i)] = params_.clamp_radius_m + span * i / e;
  node_radii_.back() = params_.outer_radius_m;
  gauss_ = gauss_legendre_unit(kQuadraturePoints);
}

double AnnularPlate::flexural_rigidity_Nm() const {
  const AnnularPlateParams& p = params_;
  return p.youngs_modulus_Pa * p.thickness_m * p.thickness_m * p.thickness_m /
         (12.0 * (1.0 - p.poisson_ratio * p.poisson_ratio));
}

double AnnularPlate::annulus_mass_kg() const {
  const AnnularPlateParams& p = params_;
  return p.density_kg_per_m3 * p.thickness_m * M_PI *
         (p.outer_radius_m * p.outer_radius_m - p.clamp_radius_m * p.clamp_radius_m);
}

double AnnularPlate::theta_factor(int n) {
  check_n(n, "theta_factor");
  return n == 0 ? 2.0 * M_PI : M_PI;
}

MembraneStress AnnularPlate::membrane_stress_per_omega2(double r) const {
  const double nu = params_.poisson_ratio, ri2 = params_.clamp_radius_m * params_.clamp_radius_m,
               ro2 = params_.outer_radius_m * params_.outer_radius_m;
  const double q = params_.density_kg_per_m3 / 8.0;
  const double b = q * (1.0 - nu) * ((1.0 + nu) * ri2 - (3.0 + nu) * ro2) * ri2 * ro2 /
                   ((1.0 - nu) * ri2 + (1.0 + nu) * ro2);
  const double a = (3.0 + nu) * q * ro2 + b / ro2;
  const double r2 = r * r;
  return {a - b / r2 - (3.0 + nu) * q * r2, a + b / r2 - (1.0 + 3.0 * nu) * q * r2};
}

double AnnularPlate::radial_displacement_per_omega2(double r) const {
  const double nu = params_.poisson_ratio, e = params_.youngs_modulus_Pa;
  const double ri2 = params_.clamp_radius_m * params_.clamp_radius_m,
               ro2 = params_.outer_radius_m * params_.outer_radius_m;
  const double q = params_.density_kg_per_m3 / 8.0;
  const double b = q * (1.0 - nu) * ((1.0 + nu) * ri2 - (3.0 + nu) * ro2) * ri2 * ro2 /
                   ((1.0 - nu) * ri2 + (1.0 + nu) * ro2);
  const double a = (3.0 + nu) * q * ro2 + b / ro2;
  const double big_a = a * (1.0 - nu) / e, big_b = b * (1.0 + nu) / e;
  return big_a * r + big_b / r - (1.0 - nu * nu) * q * r * r * r / e;
}

Eigen::MatrixXd AnnularPlate::assemble_full(Matrix which, int n) const {
  const AnnularPlateParams& p = params_;
  const int full = 2 * (p.elements + 1);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(full, full);
  const double c_n = theta_factor(n);
  const double n2 = static_cast<double>(n) * n;
  const double nu = p.poisson_ratio;
  Eigen::Matrix3d dm;
  dm << 1.0, nu, 0.0, nu, 1.0, 0.0, 0.0, 0.0, 0.5 * (1.0 - nu);
  double scale = 0.0;
  switch (which) {
    case Matrix::kStiffness: scale = c_n * flexural_rigidity_Nm(); break;
    case Matrix::kGeometric: scale = c_n * p.thickness_m; break;
    case Matrix::kMass: scale = c_n * p.density_kg_per_m3 * p.thickness_m; break;
  }
  for (int e = 0; e < p.elements; ++e) {
    const double ra = node_radii_[static_cast<size_t>(e)];
    const double len = node_radii_[static_cast<size_t>(e) + 1] - ra;
    Eigen::Matrix4d ke = Eigen::Matrix4d::Zero();
    for (size_t g = 0; g < gauss_.nodes.size(); ++g) {
      const double r = ra + len * gauss_.nodes[g];
      const double wr = len * gauss_.weights[g] * r;  // dr and the area element's r
      const Hermite h(gauss_.nodes[g], len);
      switch (which) {
        case Matrix::kStiffness: {
          Eigen::Matrix<double, 3, 4> bm;
          bm.row(0) = h.ddn.transpose();
          bm.row(1) = (h.dn / r - n2 * h.n / (r * r)).transpose();
          bm.row(2) = (2.0 * n * (h.dn / r - h.n / (r * r))).transpose();
          ke.noalias() += wr * bm.transpose() * dm * bm;
          break;
        }
        case Matrix::kGeometric: {
          const MembraneStress s = membrane_stress_per_omega2(r);
          ke.noalias() += wr * (s.radial_Pa_s2 * h.dn * h.dn.transpose() +
                                s.hoop_Pa_s2 * n2 / (r * r) * h.n * h.n.transpose());
          break;
        }
        case Matrix::kMass: ke.noalias() += wr * h.n * h.n.transpose(); break;
      }
    }
    a.block<4, 4>(2 * e, 2 * e) += scale * ke;
  }
  return 0.5 * (a + a.transpose());  // exact symmetry for the eigen solve
}

Eigen::MatrixXd AnnularPlate::stiffness(int n) const {
  check_n(n, "stiffness");
  return assemble_full(Matrix::kStiffness, n).bottomRightCorner(dofs(), dofs());
}

Eigen::MatrixXd AnnularPlate::geometric_stiffness(int n) const {
  check_n(n, "geometric_stiffness");
  return assemble_full(Matrix::kGeometric, n).bottomRightCorner(dofs(), dofs());
}

Eigen::MatrixXd AnnularPlate::mass(int n) const {
  check_n(n, "mass");
  return assemble_full(Matrix::kMass, n).bottomRightCorner(dofs(), dofs());
}

Eigen::VectorXd AnnularPlate::base_excitation_load() const {
  const Eigen::MatrixXd m_full = assemble_full(Matrix::kMass, 0);
  Eigen::VectorXd rigid = Eigen::VectorXd::Zero(m_full.rows());
  for (Eigen::Index i = 0; i < rigid.size(); i += 2) rigid[i] = 1.0;  // W = 1, dW/dr = 0
  return -(m_full * rigid).tail(dofs());
}

int AnnularPlate::element_of(double r) const {
  if (!(r >= params_.clamp_radius_m && r <= params_.outer_radius_m)) {
    std::ostringstream os;
    os.precision(17);
    os << "AnnularPlate: radius " << r << " m outside the plate [" << params_.clamp_radius_m
       << ", " << params_.outer_radius_m << "] m";
    throw std::invalid_argument(os.str());
  }
  const double span = params_.outer_radius_m - params_.clamp_radius_m;
  const int e = static_cast<int>(std::floor((r - params_.clamp_radius_m) / span * elements()));
  return std::min(std::max(e, 0), elements() - 1);
}

namespace {

// The element's four DOFs from a free-DOF vector (the clamped node's are zero).
Eigen::Vector4d element_dofs(const Eigen::VectorXd& dofs, int e) {
  Eigen::Vector4d d = Eigen::Vector4d::Zero();
  if (e > 0) d.head<2>() = dofs.segment<2>(2 * (e - 1));
  d.tail<2>() = dofs.segment<2>(2 * e);
  return d;
}

void check_size(const Eigen::VectorXd& dofs, int expected) {
  if (dofs.size() != expected)
    throw std::invalid_argument("AnnularPlate: DOF vector of size " + std::to_string(dofs.size()) +
                                ", expected " + std::to_string(expected));
}

}  // namespace

double AnnularPlate::value_at(const Eigen::VectorXd& dofs, double r) const {
  check_size(dofs, this->dofs());
  const int e = element_of(r);
  const double ra = node_radii_[static_cast<size_t>(e)];
  const double len = node_radii_[static_cast<size_t>(e) + 1] - ra;
  return Hermite((r - ra) / len, len).n.dot(element_dofs(dofs, e));
}

double AnnularPlate::slope_at(const Eigen::VectorXd& dofs, double r) const {
  check_size(dofs, this->dofs());
  const int e = element_of(r);
  const double ra = node_radii_[static_cast<size_t>(e)];
  const double len = node_radii_[static_cast<size_t>(e) + 1] - ra;
  return Hermite((r - ra) / len, len).dn.dot(element_dofs(dofs, e));
}

}  // namespace opshock
