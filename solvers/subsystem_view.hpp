#pragma once
// A NonlinearSystem that is a block of another one: a chosen subset of its unknowns and the
// rows of the same indices, with every other unknown frozen at the value of a given full
// state. The partitioned coupling scheme (solvers/partitioned_step_solver.hpp) solves the air
// bearing and the structure as two such views of the one shock system with the one Newton
// solver, so the models stay as they are and know nothing of the partitioning.
//
// evaluate() writes the view's unknowns into its copy of the full state, evaluates the whole
// system and picks the view's rows; the Jacobian's entries are copied through a slot map built
// once per pattern (view slot k <- full slot map_k), so an evaluation costs one evaluation of
// the full system plus O(view nonzeros). Not thread-safe: evaluate() uses the view's buffers.

#include "core/csc_matrix.hpp"
#include "core/nonlinear_system.hpp"

#include <Eigen/Core>

#include <vector>

namespace opshock {

class SubsystemView final : public NonlinearSystem {
 public:
  // `unknowns`: indices into `full`'s unknowns, strictly increasing, at least one. Builds the
  // full system's pattern once (binding `full` to it: the same pattern as any other binding,
  // so the slots `full` caches stay valid for its other users). `full` must outlive the view.
  SubsystemView(NonlinearSystem& full, std::vector<int> unknowns);

  // The full state that supplies the frozen unknowns (and, through gather(), a start).
  void set_frozen_state(const Eigen::VectorXd& x_full);
  // The view's unknowns taken from / written into a full state.
  Eigen::VectorXd gather(const Eigen::VectorXd& x_full) const;
  void scatter(const Eigen::VectorXd& x_view, Eigen::VectorXd& x_full) const;
  const std::vector<int>& unknowns() const { return unknowns_; }

  // NonlinearSystem
  int size() const override { return static_cast<int>(unknowns_.size()); }
  void declare_pattern(SparsityPatternBuilder& pattern) const override;
  void bind_jacobian(const CscMatrix& jacobian) override;
  void evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& residual,
                CscMatrix* jacobian) const override;
  Eigen::VectorXd residual_scale() const override;
  Eigen::VectorXd unknown_scale() const override;
  // The full system's border unknowns the view keeps (the largest indices, so they are the
  // view's trailing unknowns too).
  int dense_border_size() const override { return border_size_; }
  // The full system's projection applied to the view's unknowns (frozen ones untouched).
  bool project(Eigen::VectorXd& x) const override;

 private:
  NonlinearSystem& full_;
  std::vector<int> unknowns_;
  std::vector<int> view_index_;  // full index -> view index, -1 where frozen
  int border_size_ = 0;
  std::vector<int> full_slot_;  // view Jacobian slot -> full Jacobian slot
  // Buffers of evaluate() and project(): the full state, residual and Jacobian (its pattern
  // fixed at construction, its values overwritten by every evaluation).
  mutable Eigen::VectorXd full_x_, full_residual_, project_x_;
  mutable CscMatrix full_jacobian_;
};

}  // namespace opshock
