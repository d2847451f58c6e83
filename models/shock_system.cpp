#include "models/shock_system.hpp"

#include "core/state_layout.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace opshock {

namespace {

ShockSystemLayout make_layout(int cells, int ns, int nd, int nc) {
  StateLayout blocks;
  ShockSystemLayout l;
  l.pressure = blocks.add("pressure", cells);
  l.suspension_q = blocks.add("suspension_q", ns);
  l.suspension_v = blocks.add("suspension_v", ns);
  l.disk_q = blocks.add("disk_q", nd);
  l.disk_v = blocks.add("disk_v", nd);
  l.suspension_contacts = blocks.add("suspension_contacts", nc);
  l.slider = blocks.add("slider", 3);
  l.plane = blocks.add("plane", 3);
  l.rate = blocks.add("rate", 3);
  l.relative = blocks.add("relative", 3);
  l.loads = blocks.add("loads", 3);
  l.size = blocks.total_size();
  return l;
}

std::vector<int> point_indices(const ModalStructure& s, const char* z, const char* pitch,
                               const char* roll) {
  return {s.point_index(z), s.point_index(pitch), s.point_index(roll)};
}

Eigen::Matrix<double, 3, Eigen::Dynamic> point_rows(const ModalStructure& s,
                                                     const std::vector<int>& points) {
  Eigen::Matrix<double, 3, Eigen::Dynamic> m(3, s.modes());
  for (int k = 0; k < 3; ++k) m.row(k) = s.point_values().row(points[static_cast<std::size_t>(k)]);
  return m;
}

}  // namespace

ShockSystem::ShockSystem(const ReynoldsModel& reynolds, const ModalStructure& suspension,
                         const ModalStructure& disk, const ShockPulse& pulse,
                         const Eigen::VectorXd& steady_pressure, const Attitude& s0,
                         const HeadDiskContact* contact,
                         const SuspensionContacts* suspension_contacts)
    : reynolds_(reynolds),
      suspension_(suspension),
      disk_(disk),
      pulse_(pulse),
      contact_(contact),
      suspension_contacts_(suspension_contacts),
      contacts_(suspension_contacts ? suspension_contacts->size() : 0),
      p0_(steady_pressure),
      s0_(s0),
      layout_(make_layout(reynolds.cells(), suspension.modes(), disk.modes(), contacts_)),
      suspension_points_(suspension.points()),
      disk_points_(disk.points()),
      slider_point_(point_indices(suspension, "slider_z", "slider_pitch", "slider_roll")),
      plane_point_(point_indices(disk, "plane_z", "plane_pitch", "plane_roll")),
      phi_slider_(point_rows(suspension, slider_point_)),
      phi_plane_(point_rows(disk, plane_point_)),
      reynolds_block_(reynolds.jacobian_entries({layout_.pressure, layout_.relative})),
      suspension_block_(
          suspension.jacobian_entries({layout_.suspension_q, layout_.suspension_v})),
      disk_block_(disk.jacobian_entries({layout_.disk_q, layout_.disk_v})),
      coupling_block_(coupling_entries()) {
  if (contact_ && &contact_->surface().slider() != &reynolds.slider())
    throw std::invalid_argument("ShockSystem: the contact model is of another slider");
  if (p0_.size() != reynolds.cells())
    throw std::invalid_argument("ShockSystem: one steady pressure per cell expected");
  for (int k = 0; k < contacts_; ++k) {
    bool ours = suspension_contacts_->closure_row(k).size() == suspension.modes();
    for (const auto& [point, weight] : suspension_contacts_->params(k).point_weights)
      ours = ours && point >= 0 && point < suspension.points();
    if (!ours)
      throw std::invalid_argument("ShockSystem: the suspension contacts are of another structure");
  }
  // The steady loads (f = 0 at rest).
  static_loads_.setZero();
  Eigen::VectorXd x = initial_state();
  HeadDiskContact::Loads contact_at_rest;
  contact_loads(x, initial_memory(), contact_at_rest, nullptr, nullptr);
  const AirBearingLoads air = reynolds_.loads(x, {layout_.pressure, layout_.relative});
  static_loads_ = Eigen::Vector3d(air.force_N, air.pitch_moment_Nm, air.roll_moment_Nm) +
                  contact_at_rest.asperity + contact_at_rest.impact;
}

template <class Visit>
void ShockSystem::visit_coupling(const LoadDerivatives* d, Visit&& visit) const {
  const ShockSystemLayout& l = layout_;
  const int cells = reynolds_.cells(), ns = suspension_.modes(), nd = disk_.modes();
  for (int i = 0; i < ns; ++i)
    for (int k = 0; k < 3; ++k) visit(l.suspension_v + i, l.loads + k, -phi_slider_(k, i));
  for (int i = 0; i < nd; ++i)
    for (int k = 0; k < 3; ++k) visit(l.disk_v + i, l.loads + k, phi_plane_(k, i));
  // The suspension's contacts: -h_k w_kp at the points puts dc_k/dq_i h_k into R_v,i.
  for (int k = 0; k < contacts_; ++k) {
    const Eigen::RowVectorXd& dc = suspension_contacts_->closure_row(k);
    const int h = l.suspension_contacts + k;
    for (int i = 0; i < ns; ++i) visit(l.suspension_v + i, h, dc[i]);
    const SuspensionContacts::State* c =
        d ? &d->suspension_contacts[static_cast<std::size_t>(k)] : nullptr;
    visit(h, h, 1.0);
    for (int i = 0; i < ns; ++i)
      visit(h, l.suspension_q + i, c ? -c->d_extra_d_closure_N_per_m * dc[i] : 0.0);
    for (int i = 0; i < ns; ++i)
      visit(h, l.suspension_v + i, c ? -c->d_extra_d_rate_N_s_per_m * dc[i] : 0.0);
  }
  for (int k = 0; k < 3; ++k) {
    visit(l.slider + k, l.slider + k, 1.0);
    for (int i = 0; i < ns; ++i) visit(l.slider + k, l.suspension_q + i, -phi_slider_(k, i));
  }
  for (int k = 0; k < 3; ++k) {
    visit(l.plane + k, l.plane + k, 1.0);
    for (int i = 0; i < nd; ++i) visit(l.plane + k, l.disk_q + i, -phi_plane_(k, i));
  }
  for (int k = 0; k < 3; ++k) {
    visit(l.rate + k, l.rate + k, 1.0);
    for (int i = 0; i < ns; ++i) visit(l.rate + k, l.suspension_v + i, -phi_slider_(k, i));
    for (int i = 0; i < nd; ++i) visit(l.rate + k, l.disk_v + i, phi_plane_(k, i));
  }
  for (int k = 0; k < 3; ++k) {
    visit(l.relative + k, l.relative + k, 1.0);
    visit(l.relative + k, l.slider + k, -1.0);
    visit(l.relative + k, l.plane + k, 1.0);
  }
  for (int k = 0; k < 3; ++k) {
    for (int c = 0; c < cells; ++c)
      visit(l.loads + k, l.pressure + c, d ? -d->air.d_pressure(k, c) : 0.0);
    for (int j = 0; j < 3; ++j)
      visit(l.loads + k, l.relative + j,
            d ? -(d->air.d_attitude(k, j) + d->contact_attitude(k, j)) : 0.0);
    for (int j = 0; j < 3; ++j)
      visit(l.loads + k, l.rate + j, d ? -d->contact_rate(k, j) : 0.0);
    visit(l.loads + k, l.loads + k, 1.0);
  }
}

JacobianEntries ShockSystem::coupling_entries() const {
  JacobianEntries e;
  visit_coupling(nullptr, [&](int row, int col, double) { e.emplace_back(row, col); });
  return e;
}

void ShockSystem::declare_pattern(SparsityPatternBuilder& pattern) const {
  reynolds_block_.declare(pattern);
  suspension_block_.declare(pattern);
  disk_block_.declare(pattern);
  coupling_block_.declare(pattern);
}

void ShockSystem::bind_jacobian(const CscMatrix& jacobian) {
  reynolds_block_.bind(jacobian);
  suspension_block_.bind(jacobian);
  disk_block_.bind(jacobian);
  coupling_block_.bind(jacobian);
}

Attitude ShockSystem::attitude_at(const Eigen::VectorXd& x, int offset) const {
  return {x[offset], x[offset + 1], x[offset + 2]};
}

std::vector<SuspensionContacts::State> ShockSystem::suspension_contact_states(
    const Eigen::VectorXd& x) const {
  std::vector<SuspensionContacts::State> states;
  const int ns = suspension_.modes();
  for (int k = 0; k < contacts_; ++k)
    states.push_back(suspension_contacts_->state(k, x.segment(layout_.suspension_q, ns),
                                                 x.segment(layout_.suspension_v, ns)));
  return states;
}

void ShockSystem::contact_loads(const Eigen::VectorXd& x, const std::vector<double>& memory,
                                HeadDiskContact::Loads& loads, Eigen::Matrix3d* d_attitude,
                                Eigen::Matrix3d* d_rate, HeadDiskContact::Energy* energy) const {
  if (!contact_) {
    loads = HeadDiskContact::Loads{};
    if (d_attitude) d_attitude->setZero();
    if (d_rate) d_rate->setZero();
    if (energy) *energy = HeadDiskContact::Energy{};
    return;
  }
  loads = contact_->loads(attitude_at(x, layout_.relative), attitude_at(x, layout_.rate),
                          ContactHistory::from_memory(memory), d_attitude, d_rate, energy);
}

void ShockSystem::evaluate(const TimeLevel& level, const Eigen::VectorXd& x,
                           Eigen::VectorXd& residual, CscMatrix* jacobian) const {
  const ShockSystemLayout& l = layout_;
  const int n = reynolds_.cells(), ns = suspension_.modes(), nd = disk_.modes();
  const double a = pulse_.acceleration_m_per_s2(level.time_s);
  const bool transient = level.c0_per_s != 0.0;
  const Eigen::VectorXd history_reynolds = level.history_per_s.head(n);
  const Eigen::VectorXd history_suspension = level.history_per_s.segment(n, 2 * ns);
  const Eigen::VectorXd history_disk = level.history_per_s.tail(2 * nd);
  if (jacobian) jacobian->set_zero();

  // Reynolds rows.
  std::vector<double> values;
  const ReynoldsTimeTerm reynolds_time{level.c0_per_s, &history_reynolds};
  reynolds_.evaluate(x, {l.pressure, l.relative}, transient ? &reynolds_time : nullptr,
                     residual, jacobian ? &values : nullptr);
  if (jacobian) reynolds_block_.scatter_add(values, *jacobian);

  // Structures, loaded by f at the slider and by -f at the disk plane.
  const Eigen::Vector3d f = x.segment<3>(l.loads);
  Eigen::VectorXd suspension_loads = Eigen::VectorXd::Zero(suspension_points_);
  Eigen::VectorXd disk_loads = Eigen::VectorXd::Zero(disk_points_);
  for (int k = 0; k < 3; ++k) {
    suspension_loads[slider_point_[static_cast<std::size_t>(k)]] = f[k];
    disk_loads[plane_point_[static_cast<std::size_t>(k)]] = -f[k];
  }
  for (int k = 0; k < contacts_; ++k)
    for (const auto& [point, weight] : suspension_contacts_->params(k).point_weights)
      suspension_loads[point] -= weight * x[l.suspension_contacts + k];
  const ModalTimeTerm suspension_time{level.c0_per_s, &history_suspension};
  const ModalTimeTerm disk_time{level.c0_per_s, &history_disk};
  suspension_.evaluate(x, {l.suspension_q, l.suspension_v},
                       transient ? &suspension_time : nullptr, a, suspension_loads, residual,
                       jacobian ? &values : nullptr);
  if (jacobian) suspension_block_.scatter_add(values, *jacobian);
  disk_.evaluate(x, {l.disk_q, l.disk_v}, transient ? &disk_time : nullptr, a, disk_loads,
                 residual, jacobian ? &values : nullptr);
  if (jacobian) disk_block_.scatter_add(values, *jacobian);

  // Kinematic rows.
  const Eigen::Vector3d s = x.segment<3>(l.slider), d = x.segment<3>(l.plane);
  const Eigen::Vector3d w = x.segment<3>(l.rate), r = x.segment<3>(l.relative);
  const Eigen::Vector3d s0(s0_.z_m, s0_.pitch_rad, s0_.roll_rad);
  residual.segment<3>(l.slider) = s - s0 - phi_slider_ * x.segment(l.suspension_q, ns);
  residual.segment<3>(l.plane) = d - phi_plane_ * x.segment(l.disk_q, nd);
  residual.segment<3>(l.rate) =
      w - phi_slider_ * x.segment(l.suspension_v, ns) + phi_plane_ * x.segment(l.disk_v, nd);
  residual.segment<3>(l.relative) = r - s + d;
  const std::vector<SuspensionContacts::State> contact_states = suspension_contact_states(x);
  for (int k = 0; k < contacts_; ++k)
    residual[l.suspension_contacts + k] =
        x[l.suspension_contacts + k] - contact_states[static_cast<std::size_t>(k)].extra_load_N;

  // Load rows.
  AirBearingLoadJacobian dl;
  const AirBearingLoads air =
      reynolds_.loads(x, {l.pressure, l.relative}, jacobian ? &dl : nullptr);
  HeadDiskContact::Loads contact;
  Eigen::Matrix3d dc_attitude, dc_rate;
  contact_loads(x, level.memory, contact, jacobian ? &dc_attitude : nullptr,
                jacobian ? &dc_rate : nullptr);
  const Eigen::Vector3d l_air(air.force_N, air.pitch_moment_Nm, air.roll_moment_Nm);
  residual.segment<3>(l.loads) = f - (l_air + contact.asperity + contact.impact - static_loads_);

  if (!jacobian) return;
  values.clear();
  values.reserve(static_cast<std::size_t>(coupling_block_.size()));
  const LoadDerivatives derivatives{dl, dc_attitude, dc_rate, contact_states};
  visit_coupling(&derivatives, [&](int, int, double value) { values.push_back(value); });
  coupling_block_.scatter_add(values, *jacobian);
}

Eigen::VectorXd ShockSystem::residual_scale() const {
  const ShockSystemLayout& l = layout_;
  Eigen::VectorXd s = unknown_scale();
  s.head(reynolds_.cells()) = reynolds_.residual_scale();
  // Modal rows: R_q ~ v, R_v ~ omega^2 q for a micrometre at the points (the structures move
  // micrometres in a shock; a residual of 1e-8 of it is a 1e-14 m equilibrium error, while a
  // nanometre reference would put the rows' rounding floor above Newton's tolerance).
  const auto modal = [&](const ModalStructure& m, int q, int v) {
    for (int i = 0; i < m.modes(); ++i) {
      const double w = std::max(m.mode(i).omega_rad_per_s, 1.0);
      const double q_ref = 1e3 * s[q + i];
      s[q + i] = w * q_ref;
      s[v + i] = w * w * q_ref;
    }
  };
  modal(suspension_, l.suspension_q, l.suspension_v);
  modal(disk_, l.disk_q, l.disk_v);
  return s;
}

Eigen::VectorXd ShockSystem::unknown_scale() const {
  const ShockSystemLayout& l = layout_;
  Eigen::VectorXd s = Eigen::VectorXd::Ones(size());
  const double z = 1e-9;                                         // a nanometre
  const double angle = z / (0.5 * reynolds_.slider().params().length_m);
  const double rate = 1e4;                                      // 1/s: a 10 kHz motion
  const double load = std::max(static_loads_[0], 1e-6);
  const double length = reynolds_.slider().params().length_m;
  const auto modal = [&](const ModalStructure& m, int q, int v) {
    for (int i = 0; i < m.modes(); ++i) {
      const double phi = std::max(m.point_values().col(i).cwiseAbs().maxCoeff(), 1e-30);
      s[q + i] = z / phi;
      s[v + i] = std::max(m.mode(i).omega_rad_per_s, 1.0) * z / phi;
    }
  };
  modal(suspension_, l.suspension_q, l.suspension_v);
  modal(disk_, l.disk_q, l.disk_v);
  for (int base : {l.slider, l.plane, l.relative}) {
    s[base] = z;
    s[base + 1] = s[base + 2] = angle;
  }
  s[l.rate] = z * rate;
  s[l.rate + 1] = s[l.rate + 2] = angle * rate;
  s[l.loads] = load;
  s[l.loads + 1] = s[l.loads + 2] = load * length;
  for (int k = 0; k < contacts_; ++k) s[l.suspension_contacts + k] = load;
  return s;
}

bool ShockSystem::project(Eigen::VectorXd& x) const {
  return reynolds_.project(x, {layout_.pressure, layout_.relative});
}

int ShockSystem::storage_size() const {
  return reynolds_.cells() + 2 * suspension_.modes() + 2 * disk_.modes();
}

Eigen::VectorXd ShockSystem::storage(const Eigen::VectorXd& x) const {
  const int n = reynolds_.cells(), ns = suspension_.modes(), nd = disk_.modes();
  Eigen::VectorXd s(storage_size());
  s.head(n) = reynolds_.storage(x, {layout_.pressure, layout_.relative});
  s.segment(n, 2 * ns) = suspension_.storage(x, {layout_.suspension_q, layout_.suspension_v});
  s.tail(2 * nd) = disk_.storage(x, {layout_.disk_q, layout_.disk_v});
  return s;
}

void ShockSystem::set_error_tolerance(double displacement_tolerance_m,
                                      double gap_error_scale_cap_m) {
  if (!(displacement_tolerance_m > 0.0) || !std::isfinite(displacement_tolerance_m))
    throw std::invalid_argument("ShockSystem: the displacement tolerance must be positive");
  if (!(gap_error_scale_cap_m > 0.0))
    throw std::invalid_argument("ShockSystem: the gap's error scale cap must be positive");
  displacement_tolerance_m_ = displacement_tolerance_m;
  gap_error_scale_cap_m_ = gap_error_scale_cap_m;
}

Eigen::VectorXd ShockSystem::error_tolerance() const {
  Eigen::VectorXd t = Eigen::VectorXd::Zero(size());
  const double angle =
      displacement_tolerance_m_ / (0.5 * reynolds_.slider().params().length_m);
  for (int base : {layout_.slider, layout_.plane, layout_.relative}) {
    t[base] = displacement_tolerance_m_;
    t[base + 1] = t[base + 2] = angle;
  }
  return t;
}

Eigen::VectorXd ShockSystem::error_scale_cap() const {
  Eigen::VectorXd c = Eigen::VectorXd::Constant(size(), std::numeric_limits<double>::infinity());
  c[layout_.relative] = gap_error_scale_cap_m_;
  c[layout_.relative + 1] = c[layout_.relative + 2] =
      gap_error_scale_cap_m_ / (0.5 * reynolds_.slider().params().length_m);
  return c;
}

std::vector<double> ShockSystem::initial_memory() const {
  if (!contact_) return {};
  return ContactHistory{}.to_memory();
}

std::vector<double> ShockSystem::accepted_memory(const TimeLevel& level,
                                                 const Eigen::VectorXd& x) const {
  if (!contact_) return level.memory;
  return contact_
      ->accepted_history(attitude_at(x, layout_.relative), attitude_at(x, layout_.rate),
                         ContactHistory::from_memory(level.memory))
      .to_memory();
}

std::vector<EventFunction> ShockSystem::event_functions() const {
  if (!contact_) return {};
  return {{"surface_gap", kEventToleranceFactor * displacement_tolerance_m_,
           kEventRestartFactor * displacement_tolerance_m_}};
}

Eigen::VectorXd ShockSystem::event_values(const Eigen::VectorXd& x) const {
  if (!contact_) return {};
  const Attitude a = attitude_at(x, layout_.relative);
  const double bound = contact_->surface().lowest_bound_m(a);
  return Eigen::VectorXd::Constant(1, bound >= kEventGateFactor * displacement_tolerance_m_
                                          ? bound
                                          : contact_->lowest_surface_gap(a).gap_m);
}

Eigen::VectorXd ShockSystem::initial_state() const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(size());
  x.head(reynolds_.cells()) = p0_;
  const Eigen::Vector3d s0(s0_.z_m, s0_.pitch_rad, s0_.roll_rad);
  x.segment<3>(layout_.slider) = s0;
  x.segment<3>(layout_.relative) = s0;
  return x;
}

ShockSystemOutputs ShockSystem::outputs(const std::vector<double>& memory,
                                        const Eigen::VectorXd& x) const {
  ShockSystemOutputs o;
  o.slider = attitude_at(x, layout_.slider);
  o.plane = attitude_at(x, layout_.plane);
  o.relative = attitude_at(x, layout_.relative);
  o.relative_rate = attitude_at(x, layout_.rate);
  o.air = reynolds_.loads(x, {layout_.pressure, layout_.relative});
  contact_loads(x, memory, o.contact, nullptr, nullptr, &o.contact_energy);
  o.suspension_contacts = suspension_contact_states(x);
  const SliderGeometryParams& sp = reynolds_.slider().params();
  const Eigen::Vector2d np = sp.nominal_point_m;
  o.nominal_fly_height_m = reynolds_.gap_at_m(np.x(), np.y(), o.relative);
  for (const Eigen::Vector2d& q : sp.points_of_interest_m)
    o.poi_gap_m.push_back(reynolds_.gap_at_m(q.x(), q.y(), o.relative));
  o.min_node_gap = reynolds_.min_gap(o.relative);
  if (!contact_) {
    o.nominal_surface_gap_m = o.nominal_fly_height_m;
    o.min_gap = o.min_node_gap;
    return o;
  }
  // The real surface: the nominal point on the face inside the outline's blend, and the
  // lowest point (the nominal surface point a candidate, the search's resolution aside).
  const double r = contact_->surface().edge_blend_radius_m();
  const double nx = std::clamp(np.x(), std::min(r, 0.5 * sp.length_m),
                               std::max(sp.length_m - r, 0.5 * sp.length_m));
  const double ny = std::clamp(np.y(), std::min(r, 0.5 * sp.width_m),
                               std::max(sp.width_m - r, 0.5 * sp.width_m));
  const Eigen::Vector2d center = reynolds_.slider().center_m();
  o.nominal_surface_gap_m = gap_m(contact_->surface().surface_gap_m(nx, ny), o.relative,
                                  nx - center.x(), ny - center.y());
  const HeadDiskContact::SurfaceGap low = contact_->lowest_surface_gap(o.relative);
  o.min_gap = {low.gap_m, low.point_m.x(), low.point_m.y()};
  if (o.nominal_surface_gap_m < o.min_gap.gap_m) o.min_gap = {o.nominal_surface_gap_m, nx, ny};
  return o;
}

}  // namespace opshock
