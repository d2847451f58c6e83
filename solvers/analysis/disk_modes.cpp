#include "solvers/analysis/disk_modes.hpp"

#include "solvers/generalized_eigen.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace opshock {
namespace {

constexpr double kSecondsPerMinute = 60.0;

double spin_rad_per_s(double rpm) {
  if (!(std::isfinite(rpm) && rpm >= 0.0))
    throw std::invalid_argument("disk modes: rpm = " + std::to_string(rpm) +
                                " must be finite and >= 0");
  return rpm * 2.0 * M_PI / kSecondsPerMinute;
}

ModalBasis solve(const AnnularPlate& plate, double omega_rad_per_s, int n) {
  // Omega = 0 adds exactly zero: the spinning solve at rest is the rest solve, bit for bit.
  return solve_generalized_eigen(
      plate.stiffness(n) + (omega_rad_per_s * omega_rad_per_s) * plate.geometric_stiffness(n),
      plate.mass(n));
}

}  // namespace

ModalBasis disk_spinning_basis(const AnnularPlate& plate, double rpm, int n) {
  return solve(plate, spin_rad_per_s(rpm), n);
}

std::vector<DiskMode> compute_disk_modes(const AnnularPlate& plate, double rpm,
                                         int max_nodal_diameters, int modes_per_n) {
  const double omega = spin_rad_per_s(rpm);
  if (max_nodal_diameters < 0)
    throw std::invalid_argument("compute_disk_modes: max_nodal_diameters = " +
                                std::to_string(max_nodal_diameters) + " must be >= 0");
  if (modes_per_n < 1 || modes_per_n > plate.dofs())
    throw std::invalid_argument("compute_disk_modes: modes_per_n = " +
                                std::to_string(modes_per_n) + " must lie in [1, " +
                                std::to_string(plate.dofs()) + "] (the plate's DOFs)");
  const double f_rot_Hz = rpm / kSecondsPerMinute;
  const Eigen::VectorXd participation_load = -plate.base_excitation_load();
  std::vector<DiskMode> modes;
  for (int n = 0; n <= max_nodal_diameters; ++n) {
    const ModalBasis rest = solve(plate, 0.0, n);
    const ModalBasis spinning = solve(plate, omega, n);
    for (int m = 0; m < modes_per_n; ++m) {
      DiskMode d;
      d.n = n;
      d.m = m;
      d.frequency_Hz = rest.frequency_Hz(m);
      d.frequency_spinning_Hz = spinning.frequency_Hz(m);
      d.forward_Hz = d.frequency_spinning_Hz + n * f_rot_Hz;
      d.backward_Hz = std::abs(d.frequency_spinning_Hz - n * f_rot_Hz);
      d.participation = n == 0 ? spinning.shapes.col(m).dot(participation_load) : 0.0;
      modes.push_back(d);
    }
  }
  return modes;
}

ModalBasis disk_axisymmetric_basis(const AnnularPlate& plate, double rpm, double cutoff_Hz) {
  if (!(cutoff_Hz > 0.0))
    throw std::invalid_argument("disk_axisymmetric_basis: cutoff_Hz = " +
                                std::to_string(cutoff_Hz) + " must be > 0");
  return solve(plate, spin_rad_per_s(rpm), 0).below(cutoff_Hz);
}

}  // namespace opshock
