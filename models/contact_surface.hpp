#pragma once
// Where the slider can touch the disk (DESIGN.md 2.5): its air-bearing surface with rounded
// edges, sampled independently of the Reynolds grid and finest where the slider is lowest.
//
// The surface's gap at zero attitude (the slider's reference plane on the disk), slider frame:
//   s(x, y) = min(d0 + b(dist), d_next) - profile(x, y),
// d0 the recess depth at the point (SliderGeometry), dist its distance to the nearest edge
// across which the surface steps deeper (a recess edge, or the slider's outline), d_next the
// depth beyond that edge (infinite past the outline), profile the crown, camber and twist, and
// the edge blend of radius R
//   b(dist) = R - sqrt(R^2 - (R - dist)^2)  for dist < R,  0 beyond:
// a circular arc tangent to the face a distance R inside the sharp edge; where it would cut
// below the deeper neighbour's floor the floor continues (blending only removes the material
// standing above it). The slider's outline is rounded exactly: b = R - sqrt(R^2 - d^2), d the
// distance to the outline inset by R, so its corners are spheres of radius R. A recess's
// convex corner takes the nearer of its two edges' arcs (a ridge along the bisector, not a
// sphere: the contact there converges more slowly in the patch resolution). The gap at an attitude is gap_m(s, attitude, arms) (models/gap.hpp).
//
// Screening: a lattice of square screening cells covers the slider. Each cell keeps the lowest
// SHARP surface gap (no blend: a lower bound of s): the lowest over its corners, edge midpoints
// and centre, and SliderGeometry::min_geometric_gap_m of the cell, exact for the depth (steps,
// ramps, tapers and walls; the profile changes by ~1e-12 m over a cell). At an attitude the gap's lower bound over a cell is
// that minimum plus the attitude's plane at the cell centre minus |pitch| hx + |roll| hy (hx,
// hy the half sides), exact for the plane. The cells whose bound is below a threshold, grouped
// in 8-connected clusters, are where contact can act; each cluster's bounding box of cells is
// one contact patch of n x n elements. A patch changes only when a cell enters or leaves a
// cluster, so on a settled contact the loads are smooth in the attitude.
//
// The asperity lattice: the screening cells themselves, each sampled at its centre. The
// asperity pressure vanishes (C1) at its onset gap, and a cell's centre gap is at least its
// lower bound, so summing over the cells below the onset is the midpoint rule over the whole
// slider on a lattice that does not move: smooth in the attitude whatever the clusters do.

#include "models/elastic_contact.hpp"
#include "models/gap.hpp"
#include "models/slider_geometry.hpp"

#include <Eigen/Core>

#include <vector>

namespace opshock {

// A cluster of screening cells, by its bounding box of cell indices (inclusive).
struct ScreeningCluster {
  int i0 = 0, i1 = -1, j0 = 0, j1 = -1;
  double lowest_bound_m = 0.0;  // the lowest cell bound in it
  bool operator==(const ScreeningCluster& o) const {
    return i0 == o.i0 && i1 == o.i1 && j0 == o.j0 && j1 == o.j1;
  }
};

// A contact patch: elements of `grid` from the corner (x0, y0) [m], slider frame.
struct ContactPatchGeometry {
  ScreeningCluster cluster;
  PatchGrid grid;
  double x0_m = 0.0, y0_m = 0.0;  // corner of element 0
  // Per element (index i + nx j): the surface gap at zero attitude s and the arms from the
  // slider centre.
  std::vector<double> surface_gap_m, arm_x_m, arm_y_m;
  Eigen::Vector2d element_center_m(int e) const {
    return {x0_m + (e % grid.nx + 0.5) * grid.dx_m, y0_m + (e / grid.nx + 0.5) * grid.dy_m};
  }
};

class ContactSurface {
 public:
  // edge_blend_radius_m >= 0 (0: sharp edges); screening_cells along the slider's longer side
  // (the cells are square); patch_elements per direction of a patch. Throws
  // std::invalid_argument naming a bad value.
  ContactSurface(const SliderGeometry& slider, double edge_blend_radius_m, int screening_cells,
                 int patch_elements);

  // s(x, y) above [m], and the blend's part of it (>= 0).
  double surface_gap_m(double x_m, double y_m) const;
  double blend_drop_m(double x_m, double y_m) const;

  // The clusters of cells whose lower bound at attitude a is below threshold_m, in the order
  // of their first cell (j, then i).
  std::vector<ScreeningCluster> clusters(const Attitude& a, double threshold_m) const;
  // The cell of the lowest lower bound at attitude a: its bound [m] and its centre's arms from
  // the slider centre [m].
  struct LowestCell {
    double bound_m;
    double arm_x_m, arm_y_m;
  };
  LowestCell lowest_cell(const Attitude& a) const;
  // A lower bound on the gap over screening cell c (i + nx j) at attitude a [m]: its lowest
  // sharp depth at the attitude, less the attitude's rise over half a cell. clusters(),
  // lowest_cell() and cells_below() give what evaluating it at every cell gives.
  double cell_bound_m(int c, const Attitude& a) const;
  double lowest_bound_m(const Attitude& a) const { return lowest_cell(a).bound_m; }
  // A lower bound on the REAL surface's gap over screening cell c at attitude a [m] where the
  // cell is a smooth face (no polygon edge within the blend radius and a cell of it, farther
  // than the blend radius from the outline, not clipped): there s is a quadratic in (x, y)
  // (a depth constant or linear in the cell, and the crown, camber and twist), whose centre
  // value, gradient and second derivatives the cell's 3 x 3 raster gives exactly (checked at
  // construction at two more points), so with the plane the gap is a quadratic q and
  //   q >= q(c) - |q_x| h - |q_y| h + min(q_xx, 0) h^2 / 2 + min(q_yy, 0) h^2 / 2 - |q_xy| h^2,
  // h the half side, within the second-order terms (~1e-12 m) of the least gap over the cell:
  // far tighter than cell_bound_m's sum of the depth's and the plane's least values. -infinity
  // for any other cell.
  double smooth_cell_bound_m(int c, const Attitude& a) const;

  // The asperity lattice: each screening cell (clipped to the slider) sampled at its centre,
  // a fixed midpoint rule over the slider. The cells whose lower bound at attitude a is below
  // threshold_m, by index i + nx j; every other cell's centre gap is at least threshold_m.
  void cells_below(const Attitude& a, double threshold_m, std::vector<int>& cells) const;
  struct LatticeCell {
    double surface_gap_m;   // s at the centre
    double arm_x_m, arm_y_m;  // the centre's arms from the slider centre
    double area_m2;
  };
  const LatticeCell& lattice_cell(int c) const { return lattice_[static_cast<std::size_t>(c)]; }

  ContactPatchGeometry patch(const ScreeningCluster& cluster) const;
  // A patch over the box [x0, x1] x [y0, y1] (slider frame, m; `cluster` is kept as its
  // origin).
  ContactPatchGeometry patch(const ScreeningCluster& cluster, double x0_m, double y0_m,
                             double x1_m, double y1_m) const;

  int screening_nx() const { return nx_; }
  int screening_ny() const { return ny_; }
  double screening_cell_m() const { return cell_m_; }
  int patch_elements() const { return patch_elements_; }
  double edge_blend_radius_m() const { return blend_m_; }
  const SliderGeometry& slider() const { return slider_; }

 private:
  struct Segment {
    Eigen::Vector2d a, b;
  };
  // Blocks of kBlockCells x kBlockCells screening cells, each with a lower bound on its cells'
  // bounds: the screening evaluates cell bounds only in the blocks that may reach below a
  // threshold (a flying slider: none), with the same result as evaluating every cell.
  static constexpr int kBlockCells = 16;
  struct Block {
    int i0, i1, j0, j1;           // its cells, [i0, i1) x [j0, j1)
    double min_gap_m;             // the least cell_min_gap_m_ of its cells
    double arm_x0_m, arm_x1_m;    // the range of its cells' centre arms
    double arm_y0_m, arm_y1_m;
  };
  double block_bound_m(const Block& b, const Attitude& a) const;
  // f(c) for each cell c = i + nx j of block b, by rows.
  template <class F>
  void for_each_cell(const Block& b, F&& f) const {
    for (int j = b.j0; j < b.j1; ++j)
      for (int i = b.i0; i < b.i1; ++i) f(i + nx_ * j);
  }
  // Per block, whether its bound is below threshold_m; empty when no block's is.
  std::vector<char> open_blocks(const Attitude& a, double threshold_m) const;

  const SliderGeometry& slider_;
  double blend_m_;
  int patch_elements_;
  double length_m_, width_m_, cell_m_;
  int nx_ = 0, ny_ = 0;
  std::vector<double> cell_min_gap_m_;       // per cell, i + nx j
  // Per cell: s at its centre, its gradient and second derivatives (smooth_cell_bound_m); a NaN
  // centre value where the cell is not a smooth face.
  struct FaceQuadratic {
    double s_m, sx, sy, sxx, sxy, syy;
  };
  std::vector<FaceQuadratic> face_;
  std::vector<LatticeCell> lattice_;         // per cell, i + nx j
  std::vector<Segment> segments_;            // every polygon edge
  std::vector<std::vector<int>> cell_segments_;  // per cell: segments within R of it
  std::vector<Block> blocks_;                // bx + nbx by
  int nbx_ = 0;
};

}  // namespace opshock
