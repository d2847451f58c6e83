#pragma once
// The generalized compressible Reynolds equation of a slider air bearing, discretized by cell-
// centred finite volumes on a non-uniform tensor grid (DESIGN.md 2.1). Non-dimensional form
//   div(Lambda P H - Q P H^3 grad P) + sigma_t d(PH)/dt = 0,
// X = x / L, Y = y / L, H = h / h_ref, P = p / p_a, Lambda = 6 mu U L / (p_a h_ref^2) (a
// vector field: the disk velocity varies over the slider), sigma_t = 12 mu L^2 / (p_a h_ref^2)
// [s]. Face fluxes are exponentially fitted (Scharfetter-Gummel): exact for 1-D
// convection-diffusion with frozen coefficients, central where diffusion dominates, upwind at
// the bearing numbers 1e4-1e5 of a flying slider. P = 1 on the slider's edges.
//
// Unknowns read: the cell pressures P (a block of cells()), and the relative attitude block
// (z_m, pitch_rad, roll_rad) of slider minus disk plane; the gap is
//   h = h_geom(x, y) + z - pitch (x - x_c) + roll (y - y_c),
// and the flow sees it through the disk's roughness (models/roughness_flow.hpp: Patir-Cheng
// average flow, floored at the roughness scale; contact models carry the penetration): in
// terms of the stored (mean) gap H_T, the Couette gap H_C = H_T + sigma Phi_s and the
// conductance C (phi_x H^3 where the flow factors' fits hold),
//   div(Lambda P H_C - Q(D) P C grad P) + sigma_t d(P H_T)/dt = 0,  D = D_ref P H_T,
// all non-dimensional with h_ref (C with h_ref^3); for H = h / sigma -> infinity this is the
// equation above. The Knudsen number takes the mean gap h_T: the molecules' mean distance
// between the walls.

#include "core/jacobian_block.hpp"
#include "core/slip_model.hpp"
#include "core/tensor_grid.hpp"
#include "models/disk_velocity.hpp"
#include "models/gap.hpp"
#include "models/roughness_flow.hpp"
#include "models/slider_geometry.hpp"

#include <Eigen/Core>

#include <vector>

namespace opshock {

// Configuration keys ([air]): the values come from case_setup (air_properties).
struct AirProperties {
  double viscosity_Pa_s = 0.0;
  double mean_free_path_m = 0.0;
  double ambient_pressure_Pa = 0.0;
  SlipModel slip_model = SlipModel::kFukuiKaneko;
};

// roughness, shear_moments and threads (solver.threads) are configuration keys (case_setup's
// reynolds_options); the others are the model's own.
struct ReynoldsOptions {
  // The disk's roughness the flow goes through, and the floor of the mean gap.
  RoughnessFlowParams roughness;
  // Reference gap h_ref of the non-dimensionalization (any positive value; results do not
  // depend on it beyond round-off).
  double reference_gap_m = 25e-9;
  // Smallest admissible P (trial points of Newton are projected onto P >= min_pressure).
  double min_pressure = 1e-3;
  // Include the moments of the air's shear stress on the ABS about the load point, a slider
  // thickness above it (DESIGN.md 2.1), in the pitch and roll moments.
  bool shear_moments = false;
  // Threads the evaluation shares its cells and grid rows among (>= 1; the results do not
  // depend on it).
  int threads = 1;
};

// Air-bearing loads on the slider about its centre; signs of DESIGN.md 1: force along +z
// (away from the disk), pitch moment raising the leading edge, roll moment raising y = W.
// The moments are about the load point (the slider centre, a slider thickness above the ABS)
// and include the shear stress's moments when ReynoldsOptions::shear_moments is on.
struct AirBearingLoads {
  double force_N = 0.0;
  double positive_force_N = 0.0;
  double negative_force_N = 0.0;  // suction, <= 0
  double pitch_moment_Nm = 0.0;
  double roll_moment_Nm = 0.0;
  double shear_force_x_N = 0.0;   // the air's drag on the ABS, slider frame
  double shear_force_y_N = 0.0;
  double shear_pitch_moment_Nm = 0.0;  // part of pitch_moment_Nm: -thickness * shear_force_x
  double shear_roll_moment_Nm = 0.0;   // part of roll_moment_Nm: +thickness * shear_force_y
};

// d(force, pitch moment, roll moment) / d(cell pressures P) and / d(z, pitch, roll).
struct AirBearingLoadJacobian {
  Eigen::Matrix<double, 3, Eigen::Dynamic> d_pressure;
  Eigen::Matrix3d d_attitude;
};

// The Reynolds rows' time-derivative term, handed over by the time stepper:
// d(PH)/dt at the new time = c0 * (PH) + history[cell]. Absent for steady problems.
struct ReynoldsTimeTerm {
  double c0_per_s = 0.0;
  const Eigen::VectorXd* history_per_s = nullptr;  // size cells()
};

class ReynoldsModel {
 public:
  ReynoldsModel(const SliderGeometry& slider, TensorGrid grid, const AirProperties& air,
                const DiskMotion& disk, const ReynoldsOptions& options);

  struct Offsets {
    int pressure;  // first cell pressure in the global vector; rows of the Reynolds equations
    int attitude;  // z_m, pitch_rad, roll_rad
  };

  int cells() const { return grid_.nx() * grid_.ny(); }
  const TensorGrid& grid() const { return grid_; }
  const AirProperties& air() const { return air_; }
  const ReynoldsOptions& options() const { return options_; }
  const SliderGeometry& slider() const { return slider_; }

  // Reynolds rows: entries of row `pressure + c` (its own and neighbour pressures, then the
  // three attitude columns), in the order evaluate() writes them.
  JacobianEntries jacobian_entries(const Offsets& at) const;

  // Residual of the Reynolds rows, written at residual[at.pressure + c]; values of
  // jacobian_entries() in *jacobian_values when not null.
  void evaluate(const Eigen::VectorXd& x, const Offsets& at, const ReynoldsTimeTerm* time,
                Eigen::VectorXd& residual, std::vector<double>* jacobian_values) const;

  // The quantity under the time derivative, P H, per cell (for the stepper's history).
  Eigen::VectorXd storage(const Eigen::VectorXd& x, const Offsets& at) const;

  // Loads from the cell pressures (midpoint rule) and, when asked, their derivatives.
  // Shear stress on the slider (force per area, +x from leading to trailing edge):
  //   tau = mu U / (h_T + 2 lambda_local) - (h_T / 2) grad p,  lambda_local = lambda p_a / p,
  // the Couette part with first-order slip (continuum: mu U / h_T), grad p by central
  // differences between cell centres (P = 1 on the edges); h_T the floored mean gap of the
  // flow (Patir-Cheng's shear-stress factors phi_f, phi_fs, phi_fp are not applied: 1 + O(H^-2)).
  AirBearingLoads loads(const Eigen::VectorXd& x, const Offsets& at,
                        AirBearingLoadJacobian* jacobian = nullptr) const;

  // Physical gap [m] at every cell centre (area-averaged recess), and at a point.
  Eigen::VectorXd cell_gaps_m(const Attitude& a) const;
  double gap_at_m(double x_m, double y_m, const Attitude& a) const;
  // Smallest gap over the grid's nodes (cell corners, where pad corners sit) and the nominal
  // point, and its place.
  struct MinGap {
    double gap_m;
    double x_m;
    double y_m;
  };
  MinGap min_gap(const Attitude& a) const;

  // Pressures [Pa] of the cells from the unknowns.
  Eigen::VectorXd cell_pressures_Pa(const Eigen::VectorXd& x, const Offsets& at) const;
  // Projects the pressure block onto P >= min_pressure; true if anything changed.
  bool project(Eigen::VectorXd& x, const Offsets& at) const;

  // Typical size of each Reynolds row's residual (a Couette flux through the cell), for
  // Newton's scaled convergence test.
  Eigen::VectorXd residual_scale() const;

  double sigma_s() const { return sigma_s_; }  // 12 mu L^2 / (p_a h_ref^2)

  // Per cell (index grid().index(i, j)): the geometric gap h_geom [m] (area-averaged recess
  // depth minus profile) and the lever arms x - x_c, y - y_c [m] of the gap formula above
  // (the contact models use the flow's own cells; areas are grid().area(i, j)).
  const std::vector<double>& cell_geometric_gaps_m() const { return geometric_gap_m_; }
  const std::vector<double>& cell_arms_x_m() const { return arm_x_m_; }
  const std::vector<double>& cell_arms_y_m() const { return arm_y_m_; }

 private:
  struct CellCoefficients;
  // evaluate() with and without the Jacobian, so that a residual alone skips the derivatives:
  // the cells' coefficients, the y faces' fluxes, then each grid row's sums (its x faces'
  // fluxes computed in passing), the cells and the rows shared among options().threads
  // threads. Given the coefficients and the y faces every grid row is independent of the
  // others, and each cell's row is summed in one fixed order (west, east, south, north face,
  // then the time term): the result is the same, bit for bit, at any number of threads.
  template <bool kJacobian>
  void evaluate_rows(const Eigen::VectorXd& x, const Offsets& at, const ReynoldsTimeTerm* time,
                     Eigen::VectorXd& residual, std::vector<double>* jacobian_values) const;
  // The flux through a face between cells `left` and `right` (-1: the slider's edge), from the
  // half-cell lengths and the face's Lambda (non-dimensional); the .cpp's FaceFlux.
  template <bool kJacobian>
  auto flux_between(const std::vector<CellCoefficients>& cc, int left, int right, double half_l,
                    double half_r, double lambda) const;
  // The fluxes of the y faces (normal +Y; face row j = 0..ny at index j nx + i) into `faces`,
  // a std::vector of the .cpp's FaceFlux.
  template <bool kJacobian, class Faces>
  void y_face_fluxes(const std::vector<CellCoefficients>& cc, Faces& faces) const;
  // Grid row j's residuals, at residual[pressure + c], and, with kJacobian, its Jacobian values
  // from values[jacobian_row_start_[j]] on, in the order of jacobian_entries(): self, W, E,
  // S, N pressures, then z, pitch, roll. `time`: the time term, or null.
  template <bool kJacobian, class Faces>
  void sum_grid_row(int j, const std::vector<CellCoefficients>& cc, const Faces& y_faces,
                    const ReynoldsTimeTerm* time, int pressure, Eigen::VectorXd& residual,
                    double* values) const;
  void cell_coefficients(const Eigen::VectorXd& x, const Offsets& at,
                         std::vector<CellCoefficients>& cells) const;

  SliderGeometry slider_;
  TensorGrid grid_;
  AirProperties air_;
  DiskMotion disk_;
  ReynoldsOptions options_;
  RoughnessFlowModel roughness_;

  double length_m_;                      // L
  double h_ref_m_;
  double inverse_knudsen_per_PH_;        // D = D0 P H, D0 = sqrt(pi) h_ref / (2 lambda)
  double sigma_s_;
  Eigen::Vector2d center_m_;
  std::vector<double> geometric_gap_m_;  // per cell: area-averaged depth minus profile
  std::vector<double> node_geometric_gap_m_;  // per grid node (x fastest): depth minus profile
  std::vector<double> arm_x_m_;          // x_cell - x_c
  std::vector<double> arm_y_m_;          // y_cell - y_c
  std::vector<double> lambda_x_east_;    // Lambda_x at the east face of cell (i, j), i = 0..nx
  std::vector<double> lambda_y_north_;   // Lambda_y at the north face, j = 0..ny
  std::vector<std::size_t> jacobian_row_start_;  // grid row j's first Jacobian value, j = 0..ny
  Eigen::Matrix<double, 3, Eigen::Dynamic> load_gradient_;  // pressure part, constant
  std::vector<Eigen::Vector2d> velocity_m_per_s_;          // disk velocity at cell centres
};

}  // namespace opshock
