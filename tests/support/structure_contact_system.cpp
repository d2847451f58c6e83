#include "support/structure_contact_system.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace opshock::test_support {
namespace {

// Per contact k (unknown h = 2 modes + k): its row's h, then R_v,i's h column, its row's q_i
// and v_i, mode by mode; evaluate() writes the values in this order.
JacobianEntries contact_entries(int contacts, int modes) {
  JacobianEntries entries;
  for (int k = 0; k < contacts; ++k) {
    const int h = 2 * modes + k;
    entries.emplace_back(h, h);
    for (int i = 0; i < modes; ++i) {
      entries.emplace_back(modes + i, h);
      entries.emplace_back(h, i);
      entries.emplace_back(h, modes + i);
    }
  }
  return entries;
}

}  // namespace

StructureContactSystem::StructureContactSystem(const ModalStructure& structure,
                                               const SuspensionContacts& contacts,
                                               const ShockPulse& pulse,
                                               double displacement_tolerance_m)
    : structure_(structure),
      contacts_(contacts),
      pulse_(pulse),
      modes_(structure.modes()),
      tolerance_m_(displacement_tolerance_m),
      structure_block_(structure.jacobian_entries({0, modes_})),
      contact_block_(contact_entries(contacts.size(), modes_)) {
  if (!(tolerance_m_ > 0.0 && std::isfinite(tolerance_m_)))
    throw std::invalid_argument("StructureContactSystem: the tolerance must be positive");
  for (int k = 0; k < contacts_.size(); ++k) {
    bool ours = contacts_.closure_row(k).size() == modes_;
    for (const auto& [point, weight] : contacts_.params(k).point_weights)
      ours = ours && point >= 0 && point < structure_.points();
    if (!ours)
      throw std::invalid_argument("StructureContactSystem: contacts of another structure");
  }
}

void StructureContactSystem::declare_pattern(SparsityPatternBuilder& pattern) const {
  structure_block_.declare(pattern);
  contact_block_.declare(pattern);
}

void StructureContactSystem::bind_jacobian(const CscMatrix& jacobian) {
  structure_block_.bind(jacobian);
  contact_block_.bind(jacobian);
}

void StructureContactSystem::evaluate(const TimeLevel& level, const Eigen::VectorXd& x,
                                      Eigen::VectorXd& residual, CscMatrix* jacobian) const {
  const bool transient = level.c0_per_s != 0.0;
  const ModalTimeTerm time{level.c0_per_s, &level.history_per_s};
  Eigen::VectorXd loads = Eigen::VectorXd::Zero(structure_.points());
  for (int k = 0; k < contacts_.size(); ++k)
    for (const auto& [point, weight] : contacts_.params(k).point_weights)
      loads[point] -= weight * x[contacts_offset() + k];
  std::vector<double> values;
  structure_.evaluate(x, {0, modes_}, transient ? &time : nullptr,
                      pulse_.acceleration_m_per_s2(level.time_s), loads, residual,
                      jacobian ? &values : nullptr);
  if (jacobian) {
    jacobian->set_zero();
    structure_block_.scatter_add(values, *jacobian);
    values.clear();
  }
  // The values in contact_block_'s order.
  for (int k = 0; k < contacts_.size(); ++k) {
    const int h = contacts_offset() + k;
    const SuspensionContacts::State c = contact_state(k, x);
    residual[h] = x[h] - c.extra_load_N;
    if (!jacobian) continue;
    const Eigen::RowVectorXd& dc = contacts_.closure_row(k);
    values.push_back(1.0);
    for (int i = 0; i < modes_; ++i) {
      values.push_back(dc[i]);
      values.push_back(-c.d_extra_d_closure_N_per_m * dc[i]);
      values.push_back(-c.d_extra_d_rate_N_s_per_m * dc[i]);
    }
  }
  if (jacobian) contact_block_.scatter_add(values, *jacobian);
}

Eigen::VectorXd StructureContactSystem::unknown_scale() const {
  Eigen::VectorXd s = Eigen::VectorXd::Ones(size());
  for (int i = 0; i < modes_; ++i) {
    const double phi = std::max(structure_.point_values().col(i).cwiseAbs().maxCoeff(), 1e-30);
    s[i] = tolerance_m_ / phi;
    s[modes_ + i] = std::max(structure_.mode(i).omega_rad_per_s, 1.0) * s[i];
  }
  for (int k = 0; k < contacts_.size(); ++k)
    s[contacts_offset() + k] = contacts_.params(k).stiffness_N_per_m * tolerance_m_;
  return s;
}

Eigen::VectorXd StructureContactSystem::residual_scale() const {
  Eigen::VectorXd s = unknown_scale();
  for (int i = 0; i < modes_; ++i) {
    const double w = std::max(structure_.mode(i).omega_rad_per_s, 1.0);
    s[modes_ + i] = w * s[modes_ + i];
  }
  return s;
}

Eigen::VectorXd StructureContactSystem::error_tolerance() const {
  Eigen::VectorXd t = Eigen::VectorXd::Zero(size());
  for (int i = 0; i < modes_; ++i)
    t[i] = tolerance_m_ /
           std::max(structure_.point_values().col(i).cwiseAbs().maxCoeff(), 1e-30);
  return t;
}

Eigen::VectorXd StructureContactSystem::point_displacements(const Eigen::VectorXd& x) const {
  return structure_.point_displacements(x, {0, modes_});
}

SuspensionContacts::State StructureContactSystem::contact_state(int k,
                                                                const Eigen::VectorXd& x) const {
  return contacts_.state(k, x.head(modes_), x.segment(modes_, modes_));
}

}  // namespace opshock::test_support
