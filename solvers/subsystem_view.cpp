#include "solvers/subsystem_view.hpp"

#include <stdexcept>
#include <string>
#include <utility>

namespace opshock {

SubsystemView::SubsystemView(NonlinearSystem& full, std::vector<int> unknowns)
    : full_(full), unknowns_(std::move(unknowns)) {
  const int n = full_.size();
  if (unknowns_.empty()) throw std::invalid_argument("SubsystemView: no unknowns selected");
  view_index_.assign(static_cast<std::size_t>(n), -1);
  for (std::size_t k = 0; k < unknowns_.size(); ++k) {
    const int i = unknowns_[k];
    if (i < 0 || i >= n || (k > 0 && i <= unknowns_[k - 1]))
      throw std::invalid_argument("SubsystemView: unknown index " + std::to_string(i) +
                                  " is out of range or not strictly increasing");
    view_index_[static_cast<std::size_t>(i)] = static_cast<int>(k);
  }
  const int first_border = n - full_.dense_border_size();
  for (int i : unknowns_)
    if (i >= first_border) ++border_size_;
  full_jacobian_ = build_jacobian_pattern(full_);
  full_x_ = Eigen::VectorXd::Zero(n);
  full_residual_ = Eigen::VectorXd::Zero(n);
}

void SubsystemView::set_frozen_state(const Eigen::VectorXd& x_full) {
  if (x_full.size() != full_.size())
    throw std::invalid_argument("SubsystemView::set_frozen_state: wrong state size");
  full_x_ = x_full;
}

Eigen::VectorXd SubsystemView::gather(const Eigen::VectorXd& x_full) const {
  Eigen::VectorXd x(size());
  for (int k = 0; k < size(); ++k) x[k] = x_full[unknowns_[static_cast<std::size_t>(k)]];
  return x;
}

void SubsystemView::scatter(const Eigen::VectorXd& x_view, Eigen::VectorXd& x_full) const {
  for (int k = 0; k < size(); ++k) x_full[unknowns_[static_cast<std::size_t>(k)]] = x_view[k];
}

void SubsystemView::declare_pattern(SparsityPatternBuilder& pattern) const {
  const CscMatrix& j = full_jacobian_;
  for (int c = 0; c < size(); ++c) {
    const int col = unknowns_[static_cast<std::size_t>(c)];
    for (int p = j.col_ptr[static_cast<std::size_t>(col)];
         p < j.col_ptr[static_cast<std::size_t>(col) + 1]; ++p) {
      const int full_row = j.row_index[static_cast<std::size_t>(p)];
      const int row = view_index_[static_cast<std::size_t>(full_row)];
      if (row >= 0) pattern.add(row, c);
    }
  }
}

void SubsystemView::bind_jacobian(const CscMatrix& jacobian) {
  full_slot_.assign(jacobian.values.size(), -1);
  for (int c = 0; c < jacobian.cols; ++c)
    for (int p = jacobian.col_ptr[static_cast<std::size_t>(c)];
         p < jacobian.col_ptr[static_cast<std::size_t>(c) + 1]; ++p) {
      const int row = jacobian.row_index[static_cast<std::size_t>(p)];
      full_slot_[static_cast<std::size_t>(p)] = full_jacobian_.required_slot(
          unknowns_[static_cast<std::size_t>(row)], unknowns_[static_cast<std::size_t>(c)]);
    }
}

void SubsystemView::evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& residual,
                             CscMatrix* jacobian) const {
  scatter(x, full_x_);
  full_.evaluate(full_x_, full_residual_, jacobian ? &full_jacobian_ : nullptr);
  for (int k = 0; k < size(); ++k)
    residual[k] = full_residual_[unknowns_[static_cast<std::size_t>(k)]];
  if (!jacobian) return;
  if (jacobian->values.size() != full_slot_.size())
    throw std::logic_error("SubsystemView::evaluate: the Jacobian is not the bound pattern");
  for (std::size_t p = 0; p < full_slot_.size(); ++p)
    jacobian->values[p] = full_jacobian_.values[static_cast<std::size_t>(full_slot_[p])];
}

Eigen::VectorXd SubsystemView::residual_scale() const { return gather(full_.residual_scale()); }

Eigen::VectorXd SubsystemView::unknown_scale() const { return gather(full_.unknown_scale()); }

bool SubsystemView::project(Eigen::VectorXd& x) const {
  project_x_ = full_x_;
  scatter(x, project_x_);
  if (!full_.project(project_x_)) return false;
  const Eigen::VectorXd projected = gather(project_x_);
  const bool changed = projected != x;
  x = projected;
  return changed;
}

}  // namespace opshock
