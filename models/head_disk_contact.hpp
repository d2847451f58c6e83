#pragma once
// Head-disk contact (DESIGN.md 2.5): Greenwood-Williamson asperity contact below the glide
// height and the elastic-plastic impact with Hunt-Crossley damping where the slider's surface
// interpenetrates the disk, as pressures on contact patches of that surface (independent of
// the Reynolds cells) and their loads on the slider.
//
// Asperity pressure at a local gap h (separation of the slider surface from the disk's
// summit mean plane) [Pa]:
//   p_a(h) = (4/3) eta E' sqrt(R) * integral_{h}^{h_g} (s - h)^{3/2} phi(s) ds,  h < h_g; 0 above,
// with summit heights s normal N(0, sigma_s) truncated at the glide height h_g and
// RENORMALIZED: phi(s) = exp(-s^2 / (2 sigma_s^2)) / (sigma_s sqrt(2 pi) Phi(h_g / sigma_s)) for
// s <= h_g, 0 above (Phi the standard normal distribution function), so that eta is the
// density of the summits present, all of them below h_g. The integral is taken over
// s in [max(h, -8 sigma_s), min(h_g, 8 sigma_s)] (the normal density beyond 8 sigma_s is
// below 1.3e-14 of its peak), with s - h = u^2 and Gauss-Legendre in u: the integrand
// 2 u^4 phi(h + u^2) is smooth, so p_a is smooth in h, and p_a and dp_a/dh vanish at the upper
// limit (C1 at h = h_g).
//
// Impact (DESIGN.md 2.5): where the slider's surface (models/contact_surface.hpp: its real
// surface with blended edges, sampled on contact patches finer than the Reynolds cells where
// the slider is lowest) interpenetrates the disk, the pressure of the elastic-perfectly-plastic
// half-space pair (models/elastic_contact.hpp: Boussinesq influence coefficients, p >= 0,
// gap >= 0, p gap = 0, p <= the hardness) on each patch, times the Hunt-Crossley factor
//   g(1 + alpha delta_rate),  delta_rate = -dh/dt at the element,
// with
//  - alpha = c(e) / v_impact, v_impact for each patch (each contact) the largest of: the
//    approach speed of the lowest point recorded when it came within the asperity onset of the
//    disk, approaching (at least min_impact_speed_m_per_s); the fastest approach the patch's
//    contact showed at the accepted steps since it began (both in the ContactHistory that
//    accepted_history keeps); and the current approach speed of the patch's fastest
//    interpenetrating element (none recorded yet: a step that jumps from clear flight into
//    interpenetration; a stale speed of an earlier, slower approach; or a part of the slider
//    that comes down faster than its lowest point did, as when it rotates onto a second edge),
//    then a function of the rate (and so in the rate derivative); so no element's factor
//    exceeds 1 + c while it approaches. The speed is each contact's, not one for the whole
//    slider: a slider that touched slowly and then rotates on its contact brings other parts
//    down many times faster than its lowest point came, and dividing their approach by the
//    lowest point's speed would multiply their elastic force by far more than 1 + c.
//  - g(q) a smooth clip of the damping factor at a small floor f > 0, so that the damping never
//    pulls (no tension) and a slider inside the disk always feels a force, also while it leaves
//    faster than the surfaces recover:
//      g = q (q >= f + b),  f + (q - f + b)^2 / (4 b) (|q - f| < b),  f (q <= f - b),
//    b = damping_clip_width, f = damping_floor.
// c(e) is calibrated at construction on a single mass m on a contact of any force-penetration
// law K(x), entering at speed v: m x'' = -K(x) g(1 + (c / v) x'), x the penetration depth. With
// V = x' / v, dV/dx = -(K(x) / (m v^2)) g(1 + c V) / V separates; integrating from entry
// (V = 1) to exit (V = -e) at the same depth, where int K dx in and out cancels:
//   F(c, e) = integral_{-e}^{1} V / g(1 + c V) dV = 0,
// free of v, m and of K: a body hitting at any speed rebounds with exactly e wherever its
// contact is a single point moving along the normal. F is closed-form on the pieces g = q and
// g = f and Gauss-Legendre on the smooth blend, decreasing in c from (1 - e^2) / 2 at c = 0,
// so c(e) is its root (c = 0 for e = 1). Where the clip never acts (1 - c e >= f + b at exit)
// this is the exact calibration of the unclipped linear Hunt-Crossley law; weak damping gives
// e = 1 - 2c/3 + 4c^2/9 + O(c^3). The plastic cap is memoryless (no permanent dent is kept):
// the energy lost to plastic flow is part of e.
//
// Loads on the slider: force along +z (away from the disk), pitch moment raising the leading
// edge, roll moment raising y = W, about the slider centre. The asperity pressure
// (ContactLaw::asperity_on_slider: saturating below the summits' mean plane) acts on the
// screening cells below the asperity onset, each at its centre (ContactSurface's asperity
// lattice: a midpoint rule that does not move with the clusters, so the asperity loads are C1
// in the attitude; GW is smooth in the gap), the elastic-plastic pressure on the elements of
// the patches of the cells that can interpenetrate (lower bound < 0: a tighter box, finer
// elements), each refined up to kMaxRefinements times to the box of its interpenetrating
// elements with one element of margin while that is at most half as wide or long (a corner's
// contact of a fraction of a micrometre gets elements of a few nanometres), never to a box
// whose elements all clear the disk. A cluster whose patch has no element inside the disk
// while its real surface is (a corner's sphere between the element centres: its lowest point,
// found by the search of lowest_surface_gap over the cluster's cells, has a negative gap) gets
// an onset patch about that point instead: elements of 3 / n of the cluster patch's, the
// lowest point at the centre of one of them (the box shifted within the cluster's box), then
// refined as above; so wherever the real surface is inside the disk an element is, and the
// contact carries a force. Patches are
// elastically independent of each other (their interaction is neglected: they are apart by a
// screening cell). The contact loads depend only on the relative attitude and its rate.
//
// The contact's work on the slider (HeadDiskContact::Energy): its loads' power (loads . rate)
// is, element by element of the impact patches (area A, rigid gap h, its rate hdot = dh . rate,
// pressure p of the elastic-plastic solve, damping factor g),
//   A p g hdot = A p hdot + A p (g - 1) hdot,
// plus the asperity loads' power. The elastic-plastic pressure is the minimizer of
// (1/2) p'Kp + h'p over 0 <= p <= H (models/elastic_contact.hpp), so by the envelope theorem
// A sum p hdot = -dV/dt with the potential V = -A ((1/2) p'Kp + h'p). With the deformed gap
// g_d = h + Kp (0 on the elastic set E, <= 0 on the plastic set U, where p = H):
//   V = U_el + U_pl,  U_el = (A/2) sum p (g_d - h)   (the half-space's elastic energy),
//                     U_pl = A H sum_U (-g_d)      (the hardness times the plastic overlap),
// and the powers split as
//   elastic  -dU_el/dt = -A sum (Kp) dp/dt = A sum_E h dp/dt    (dp/dt = the pressure's
//            attitude derivative times the rate: zero off E),
//   plastic  A sum p hdot + dU_el/dt = -dU_pl/dt,
//   damping  A sum p (g - 1) hdot <= 0 (g > 1 exactly while the element approaches, hdot < 0,
//            and g < 1 while it leaves: Hunt-Crossley's part always dissipates).
// The plastic cap keeps no dent: U_pl, like U_el, is a function of the attitude and returns to
// zero after release, so over a whole impact the elastic and plastic works cancel and the
// impact's loss is the damping's (calibrated with e to include plastic flow).
//
// Not thread-safe: the patches' geometry, influence tables and last active sets are cached
// (results do not depend on the cache).

#include "core/quadrature.hpp"
#include "models/contact_surface.hpp"
#include "models/elastic_contact.hpp"
#include "models/reynolds.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace opshock {

// The first ten fields are configuration keys (case_setup's contact_params gives their
// values; value-initialized they are zero and invalid); the rest are the model's own.
struct ContactParams {
  double summit_height_std_m = 0.0;              // sigma_s
  double summit_density_per_m2 = 0.0;            // eta
  double summit_radius_m = 0.0;                  // R
  double composite_modulus_Pa = 0.0;             // E' of slider and disk
  double glide_height_m = 0.0;                   // h_g: no summit above it
  double coefficient_of_restitution = 0.0;       // e in (0, 1]
  double hardness_Pa = 0.0;                      // of the softer surface
  double edge_blend_radius_m = -1.0;             // of the slider's edges (0: sharp)
  int patch_elements = 0;                        // per direction of a contact patch
  int screening_cells = 0;                       // along the slider's longer side
  double damping_clip_width = 0.05;              // b: half-width of the clip of 1 + alpha rate
  double damping_floor = 0.02;                   // f: the damping factor's floor
  double min_impact_speed_m_per_s = 1e-3;        // floor of the recorded impact speed
  // Gauss-Legendre points of the asperity integral (in u, s - h = u^2).
  int quadrature_points = 48;
  // std::invalid_argument naming the bad field and its value.
  void validate() const;
};

// Hunt-Crossley calibration (above): the rebound speed ratio e(c), the root of F(c, e) = 0, for
// damping coefficient c >= 0, clip half-width b and floor f (b > 0, f > 0, f + b <= 0.5).
double hunt_crossley_restitution(double damping_coefficient, double clip_width, double floor);
// The c >= 0 with e(c) = restitution, 0 < restitution <= 1 (c = 0 for e = 1).
double hunt_crossley_damping_for_restitution(double restitution, double clip_width,
                                             double floor);

// The pointwise contact laws of one set of parameters.
class ContactLaw {
 public:
  explicit ContactLaw(const ContactParams& params);

  struct Asperity {
    double pressure_Pa;
    double dp_dgap_Pa_per_m;
  };
  // Greenwood-Williamson pressure and slope at a local gap [m].
  Asperity asperity(double gap_m) const;
  // The asperity pressure the slider feels: Greenwood-Williamson at gaps >= 0; below the
  // summits' mean plane, where the elastic-plastic contact of the bulk carries the
  // interpenetration and the summits are flattened, it saturates C1 from p0 = p_a(0),
  // s0 = dp_a/dh(0) < 0:  p = p0 + |s0| sigma_s (1 - exp(h / sigma_s)),  at most p0 + |s0| sigma_s.
  Asperity asperity_on_slider(double gap_m) const;

  struct Damping {
    double factor;             // g(1 - alpha dh/dt)
    double dfactor_drate;      // d g / d(dh/dt) [s/m]
    double dfactor_dspeed;     // d g / d(impact speed) [s/m]; 0 where the floor acts
  };
  // The Hunt-Crossley factor at gap rate dh/dt [m/s] and impact speed [m/s] (values below
  // min_impact_speed_m_per_s use that floor).
  Damping damping(double gap_rate_m_per_s, double impact_speed_m_per_s) const;

  // Gap below which the asperity law acts: min(h_g, 8 sigma_s).
  double asperity_onset_gap_m() const { return asperity_onset_m_; }
  // c(e) of the Hunt-Crossley factor alpha = c / v_impact.
  double damping_coefficient() const { return damping_coefficient_; }
  const ContactParams& params() const { return params_; }

 private:
  ContactParams params_;
  double asperity_constant_;   // (4/3) eta E' sqrt(R) / (sigma_s sqrt(2 pi) Phi(h_g / sigma_s))
  double asperity_onset_m_;    // upper limit of the summit heights integrated
  double asperity_floor_m_;    // lower limit, -8 sigma_s
  double damping_coefficient_;
  QuadratureRule rule_;         // Gauss-Legendre on [0, 1], quadrature_points
  Asperity at_mean_plane_{0.0, 0.0};  // asperity(0): where asperity_on_slider saturates from
};

// What the head-disk contact remembers between time steps: it changes only when a step is
// accepted (HeadDiskContact::accepted_history), so the stepper keeps it with its record of
// accepted steps and a rejected step or a restart sees it unchanged.
struct ContactHistory {
  // An impact patch's box at the last accepted step (x0, y0)-(x1, y1) [m, slider frame] and the
  // impact speed of its contact.
  struct KeptBox {
    double x0_m, y0_m, x1_m, y1_m;
    double impact_speed_m_per_s;
  };
  double impact_speed_m_per_s = 0.0;  // the lowest point's at the asperity onset; 0: no impact
  std::vector<KeptBox> boxes;

  // As the stepper's generic memory (TimeLevel::memory): the impact speed, then each box's
  // five values in KeptBox's order.
  std::vector<double> to_memory() const;
  // The inverse of to_memory (std::invalid_argument for a memory of the wrong size).
  static ContactHistory from_memory(const std::vector<double>& memory);
};

class HeadDiskContact {
 public:
  // The slider of the Reynolds model (its geometry only; the contact does not use the cells).
  HeadDiskContact(const ContactParams& params, const ReynoldsModel& reynolds);
  HeadDiskContact(const ContactParams& params, const SliderGeometry& slider);
  ~HeadDiskContact();

  struct Loads {
    double asperity_force_N = 0.0;
    double impact_force_N = 0.0;
    Eigen::Vector3d asperity = Eigen::Vector3d::Zero();  // force [N], pitch, roll moment [N m]
    Eigen::Vector3d impact = Eigen::Vector3d::Zero();
    double max_asperity_pressure_Pa = 0.0;
    double max_impact_pressure_Pa = 0.0;     // elastic-plastic (<= hardness), before damping
    double contact_area_m2 = 0.0;            // elements carrying impact pressure
    double max_penetration_m = 0.0;          // largest rigid interpenetration (elastic approach)
    Eigen::Vector2d penetration_point_m = Eigen::Vector2d::Constant(kNaN);  // where, slider frame
    // Lowest gap of the contact surface over the patches (+inf with none) and where.
    double min_gap_m = std::numeric_limits<double>::infinity();
    Eigen::Vector2d min_gap_point_m = Eigen::Vector2d::Constant(kNaN);
    int patches = 0;
    // The boxes (x0, y0, x1, y1) [m] of the impact patches solved (refined), slider frame.
    std::vector<Eigen::Vector4d> impact_boxes_m;
    int elements_in_contact = 0;  // pressed elements (impact)
    int plastic_elements = 0;     // of them at the hardness
    bool converged = true;        // every patch's active sets settled
    Eigen::Vector3d total() const { return asperity + impact; }
    bool in_contact() const { return max_asperity_pressure_Pa > 0.0 || elements_in_contact > 0; }
    static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  };

  // The contact's energies at a state and the powers of its loads on the slider at the rate
  // (header): elastic_power_W + plastic_power_W + damping_power_W = impact . rate, and with
  // asperity_power_W = asperity . rate the whole power, to rounding.
  struct Energy {
    double elastic_J = 0.0;  // U_el: the half-space's elastic energy of the impact patches
    double plastic_J = 0.0;  // U_pl: the hardness times the plastic overlap volume
    double asperity_power_W = 0.0;
    double elastic_power_W = 0.0;  // -dU_el/dt
    double plastic_power_W = 0.0;  // -dU_pl/dt
    double damping_power_W = 0.0;  // Hunt-Crossley's part, <= 0
  };

  // Loads for the relative attitude a (slider minus disk plane), its rate a_rate (d/dt of z,
  // pitch, roll) and the history kept by accepted_history. d_attitude, d_rate (when not null):
  // 3 x 3 Jacobians of the total (asperity + impact) loads, rows force / pitch / roll moment,
  // columns z / pitch / roll and their rates. energy (when not null): the energies and powers
  // (header) at the state.
  Loads loads(const Attitude& a, const Attitude& a_rate, const ContactHistory& history,
              Eigen::Matrix3d* d_attitude, Eigen::Matrix3d* d_rate,
              Energy* energy = nullptr) const;
  // Static loads: the loads at rest (zero rate: the damping factor is 1) with no history.
  Loads loads(const Attitude& a, Eigen::Matrix3d* d_attitude = nullptr) const;

  // The history after an accepted time step at attitude a and rate a_rate, from the one before
  // it; the lowest point is the centre of the lowest screening cell.
  //  - The impact speed: 0 (the impact is over) when the slider is clear of the disk by the
  //    asperity onset, or out of it (no cell can interpenetrate) and leaving; otherwise, with no
  //    speed recorded and the lowest point approaching, max(its approach speed,
  //    min_impact_speed_m_per_s); else unchanged.
  //  - The boxes of the impact patches at this state, each widened by kKeptBoxWidening of its
  //    size per side (within its cluster's box): during the next step a cluster whose
  //    interpenetrating elements lie in a kept box uses it, so the discretization does not
  //    change within a step's Newton solve (a new contact, or one that outgrows its box, takes
  //    a fresh box). Each box keeps its contact's impact speed: the largest of the speeds of the
  //    previous boxes that overlap its cluster's box and the fastest approach of its
  //    interpenetrating elements now.
  ContactHistory accepted_history(const Attitude& a, const Attitude& a_rate,
                                  const ContactHistory& previous) const;

  // The lowest gap of the slider's real surface (ContactSurface::surface_gap_m: its recesses,
  // crown, camber and twist, and the blended edges and corners the contact acts on) at
  // attitude a over the whole slider, and where (slider frame). Branch and bound over the
  // screening cells: a cell is searched while its lower bound (the sharp surface's,
  // ContactSurface::cell_bound_m, with the least lift of the outline's blend over the cell) is
  // below the lowest gap found less kSurfaceGapPruning_m, on a 5 x 5 grid of its box and then
  // by halving a 3 x 3 pattern about the best point down to kSurfaceGapResolution_m. The
  // result is continuous in the attitude (to the search's resolution) and independent of the
  // contact patches; where it is negative the contact carries an impact force.
  struct SurfaceGap {
    double gap_m;
    Eigen::Vector2d point_m;
  };
  SurfaceGap lowest_surface_gap(const Attitude& a) const;
  // The same over the cells of a cluster's box, below below_m and pruned without slack (the
  // onset patches' search: it finds a point of the cluster at least as low as
  // lowest_surface_gap does there); gap below_m and a NaN point when none is below it.
  SurfaceGap lowest_surface_gap(const Attitude& a, const ScreeningCluster& cluster,
                                double below_m) const;
  // The pattern search's final spacing [m]: a point this far from the minimum lies above it by
  // at most spacing^2 / (2 R) on the blend (curvature 1 / R; 1e-11 m at R = 5 um) or the tilt
  // times the spacing at a kink (an edge; 1e-11 m at 1 mrad).
  static constexpr double kSurfaceGapResolution_m = 1e-8;
  // A cell whose bound is within this of the lowest gap found is not searched [m]: it can hold
  // a gap at most this much lower (a face's cells tie with the cell of the lowest point).
  static constexpr double kSurfaceGapPruning_m = 1e-11;

  const ContactLaw& law() const { return law_; }
  const ContactSurface& surface() const { return surface_; }

 private:
  struct PatchCache;
  // The lowest gap in screening cell c's box at attitude a: a 5 x 5 grid, then a 3 x 3
  // pattern about the best point, halved until finer than kSurfaceGapResolution_m, each point
  // clipped to the box.
  SurfaceGap search_screening_cell(const Attitude& a, int c) const;
  // Branch and bound over `cells` (searched by their blended bound, lowest first, while it is
  // below the best found less `slack_m`), from `best`.
  void search_cells(const Attitude& a, const std::vector<int>& cells, double slack_m,
                    SurfaceGap& best) const;
  // A lower bound [m] of the gap over screening cell c's box at attitude a: the sharp
  // surface's (ContactSurface::cell_bound_m) with the least lift of the outline's blend.
  double blended_cell_bound_m(const Attitude& a, int c) const;
  struct CachedPatch;
  CachedPatch& cached(const ScreeningCluster& cluster) const;
  CachedPatch& cached(const ScreeningCluster& cluster, double x0_m, double y0_m, double x1_m,
                      double y1_m) const;
  // Refinements of an impact patch to the box of its interpenetrating elements.
  static constexpr int kMaxRefinements = 3;
  // A kept box is the refined box widened by this fraction of its size on each side.
  static constexpr double kKeptBoxWidening = 0.1;
  using KeptBox = ContactHistory::KeptBox;
  // The lowest gap met over the patches' elements and where (slider frame).
  struct LowestGap {
    double gap_m = std::numeric_limits<double>::infinity();
    Eigen::Vector2d point_m = Eigen::Vector2d::Constant(Loads::kNaN);
    void add(const ContactPatchGeometry& g, const Eigen::VectorXd& h);
  };
  // An impact patch to solve: the patch, its elements' rigid gaps, and the impact speed its
  // contact has recorded (the history's, or the kept boxes' over its cluster's box).
  struct ImpactPatch {
    CachedPatch* patch;
    Eigen::VectorXd gap_m;
    double recorded_speed_m_per_s;
  };
  // The impact speed a patch's damping divides by, and whether (then with its gradient with
  // respect to the attitude rate) it is the current approach of the fastest element.
  struct ImpactSpeed {
    double speed_m_per_s = 0.0;
    bool from_rate = false;
    Eigen::Vector3d d_rate = Eigen::Vector3d::Zero();
  };

  // The first of `boxes` not yet used that overlaps the cluster's patch and holds every
  // interpenetrating element (h < 0) of it; -1 if none.
  static int holding_box(const CachedPatch& cluster_patch, const Eigen::VectorXd& h,
                         const std::vector<KeptBox>& boxes, const std::vector<char>& used);
  // The largest impact speed of the boxes that overlap a cluster's patch box (0 if none): the
  // contact the cluster continues, also where it has outgrown its box.
  static double recorded_impact_speed(const CachedPatch& cluster_patch,
                                      const std::vector<KeptBox>& boxes);
  // The fastest approach -dh/dt among a patch's interpenetrating elements (h < 0) at attitude
  // rate w, and its gradient with respect to the rate (when not null).
  static double fastest_approach_m_per_s(const CachedPatch& patch, const Eigen::VectorXd& h,
                                         const Eigen::Vector3d& w, Eigen::Vector3d* d_rate);

  // The steps of loads(): the Greenwood-Williamson loads on the asperity lattice's cells below
  // the onset; for each cluster that may interpenetrate, its impact patch (a kept box that
  // holds its contact, else the cluster's box refined), the patch's impact speed, its
  // elastic-plastic solve and its damped loads.
  void add_asperity_loads(const Attitude& a, Loads& out, Eigen::Matrix3d* d_attitude) const;
  ImpactPatch impact_patch(const ScreeningCluster& cluster, const Attitude& a,
                           const ContactHistory& history, std::vector<char>& used_boxes,
                           LowestGap& lowest) const;
  static ImpactSpeed impact_speed(const ImpactPatch& impact, const Eigen::Vector3d& w);
  const ElasticPatchSolver::Solution& solve_patch(CachedPatch& patch,
                                                  const Eigen::VectorXd& h) const;
  // The pressure's derivative with respect to the attitude (elements x 3) of the last solve.
  const Eigen::MatrixXd& pressure_derivative(CachedPatch& patch) const;
  void add_impact_loads(const CachedPatch& patch, const Eigen::VectorXd& h,
                        const ElasticPatchSolver::Solution& solution, const Eigen::Vector3d& w,
                        const ImpactSpeed& speed, Loads& out, Eigen::Matrix3d* d_attitude,
                        Eigen::Matrix3d* d_rate) const;
  // From the cluster's patch `start`, with its gaps h at attitude a, the patch refined to the
  // box of its interpenetrating elements, never to one whose elements all clear the disk; h
  // becomes the refined patch's gaps.
  CachedPatch& refine(const ScreeningCluster& cluster, CachedPatch* start, const Attitude& a,
                      Eigen::VectorXd& h, LowestGap& lowest) const;
  // For a cluster whose chosen patch has no element inside the disk: the onset patch about the
  // lowest point of its real surface (header), refined, with its gaps in h; null when that
  // surface clears the disk.
  CachedPatch* onset_patch(const ScreeningCluster& cluster, const Attitude& a,
                           Eigen::VectorXd& h, LowestGap& lowest) const;
  // The energies and powers of one impact patch (header) added to `energy`.
  void add_impact_energy(CachedPatch& patch, const Eigen::VectorXd& h,
                         const ElasticPatchSolver::Solution& solution, const Eigen::Vector3d& w,
                         const ImpactSpeed& speed, Energy& energy) const;
  // The approach speed -dh/dt of the lowest point (the centre of the lowest screening cell) at
  // attitude a and rate.
  double approach_speed_m_per_s(const Attitude& a, const Attitude& rate) const;

  ContactLaw law_;
  ContactSurface surface_;
  std::unique_ptr<PatchCache> cache_;
};

}  // namespace opshock
