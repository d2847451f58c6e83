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
//    contact showed at the accepted steps since it began (both the memory, kept by
//    update_impact_speeds); and the current approach speed of the patch's fastest
//    interpenetrating element (none recorded yet: a step that jumps from clear flight into
//    interpenetration; a stale speed of an earlier, slower approach; or a part of the slider
//    that comes down faster than its lowest point did, as when it rotates onto a second edge),
//    then a function of the rate (and so in the rate derivative); so no element's factor
//    exceeds 1 + c while it approaches. (With one slider-wide speed, that of the lowest point, a
//    slider that touched slowly and then rotated on its contact, parts of it coming down at 30
//    times that speed, put factors of up to about 40 on those parts' elastic force: spikes of up
//    to 20 times the elastic force in the +550 G slap.)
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
// contact of a fraction of a micrometre gets elements of a few nanometres). Patches are
// elastically independent of each other (their interaction is neglected: they are apart by a
// screening cell). The contact loads depend only on the relative attitude and its rate.
//
// Not thread-safe: the patches' geometry, influence tables and last active sets are cached
// (results do not depend on the cache).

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
  std::vector<double> nodes_;    // Gauss-Legendre on [0, 1]
  std::vector<double> weights_;
  Asperity at_mean_plane_{0.0, 0.0};  // asperity(0): where asperity_on_slider saturates from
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

  // Loads for the relative attitude a (slider minus disk plane) and its rate a_rate (d/dt of
  // z, pitch, roll); memory as kept by update_impact_speeds (size memory_size()).
  // d_attitude, d_rate (when not null): 3 x 3 Jacobians of the total (asperity + impact)
  // loads, rows force / pitch / roll moment, columns z / pitch / roll and their rates.
  Loads loads(const Attitude& a, const Attitude& a_rate, const std::vector<double>& memory,
              Eigen::Matrix3d* d_attitude, Eigen::Matrix3d* d_rate) const;
  // Static loads (zero rate: the damping factor is 1, no impact speed needed).
  Loads loads(const Attitude& a, Eigen::Matrix3d* d_attitude = nullptr) const;

  // The memory: the impact speed [m/s] (0 between impacts), then the boxes (x0, y0, x1, y1)
  // [m] of the impact patches at the last accepted step with their contacts' impact speeds
  // [m/s], kValuesPerBox values each.
  int memory_size() const { return 1; }  // at the start: the speed 0, no boxes
  // After an accepted time step, with the lowest point the centre of the lowest screening cell:
  // the impact is over (0) when the slider is clear of the disk by the asperity onset, or out
  // of it (no cell can interpenetrate) and leaving; otherwise, with no speed recorded and the
  // lowest point approaching, record max(its approach speed, min_impact_speed_m_per_s). The
  // boxes of the impact patches at this state, each widened by kKeptBoxWidening of its size per side
  // (within its cluster's box), are kept: during the next step a cluster whose interpenetrating
  // elements lie in a kept box uses it, so the discretization does not change within a step's
  // Newton solve (a new contact, or one that outgrows its box, takes a fresh box). Each box
  // keeps its contact's impact speed: the largest of the speeds recorded by the kept boxes that
  // overlap its cluster's box and the fastest approach of its interpenetrating elements now.
  void update_impact_speeds(const Attitude& a, const Attitude& a_rate,
                            std::vector<double>& memory) const;

  const ContactLaw& law() const { return law_; }
  const ContactSurface& surface() const { return surface_; }

 private:
  struct PatchCache;
  struct CachedPatch;
  CachedPatch& cached(const ScreeningCluster& cluster) const;
  CachedPatch& cached(const ScreeningCluster& cluster, double x0_m, double y0_m, double x1_m,
                      double y1_m) const;
  // Refinements of an impact patch to the box of its interpenetrating elements.
  static constexpr int kMaxRefinements = 3;
  // A kept box is the refined box widened by this fraction of its size on each side.
  static constexpr double kKeptBoxWidening = 0.1;
  // An impact patch's box kept from the last accepted step [m] and its contact's impact speed.
  struct KeptBox {
    double x0_m, y0_m, x1_m, y1_m;
    double impact_speed_m_per_s;
  };
  static constexpr std::size_t kValuesPerBox = 5;
  // The boxes of a memory (std::invalid_argument for a memory of the wrong size).
  static std::vector<KeptBox> kept_boxes(const std::vector<double>& memory);
  // The first of `boxes` not yet used that holds every interpenetrating element (h < 0) of the
  // patch g; -1 if none.
  static int holding_box(const ContactPatchGeometry& g, const Eigen::VectorXd& h,
                         const std::vector<KeptBox>& boxes, const std::vector<char>& used);
  // The largest impact speed of the boxes that overlap a cluster's patch box (0 if none): the
  // contact the cluster continues, also where it has outgrown its box.
  static double recorded_impact_speed(const CachedPatch& cluster_patch,
                                      const std::vector<KeptBox>& boxes);
  // The fastest approach -dh/dt among a patch's interpenetrating elements (h < 0) at attitude
  // rate w, and its gradient with respect to the rate (when not null).
  static double fastest_approach_m_per_s(const CachedPatch& patch, const Eigen::VectorXd& h,
                                         const Eigen::Vector3d& w, Eigen::Vector3d* d_rate);
  // `frozen` (or null): impact patch boxes kept from the last accepted step.
  Loads evaluate(const Attitude& a, const Attitude* rate, double impact_speed_m_per_s,
                 const std::vector<KeptBox>* frozen, Eigen::Matrix3d* d_attitude,
                 Eigen::Matrix3d* d_rate) const;
  template <class Gaps>
  CachedPatch& refine(const ScreeningCluster& cluster, CachedPatch* start,
                      Eigen::VectorXd& h, Gaps&& gaps) const;
  // The approach speed -dh/dt of the lowest point (the centre of the lowest screening cell) at
  // attitude a and rate, and its gradient with respect to the rate (when not null).
  double approach_speed_m_per_s(const Attitude& a, const Attitude& rate,
                                Eigen::Vector3d* d_rate = nullptr) const;

  ContactLaw law_;
  ContactSurface surface_;
  std::unique_ptr<PatchCache> cache_;
};

}  // namespace opshock
