#pragma once
// A NonlinearSystem that is one implicit time step of a first-order system in conservation
// form (DESIGN.md 3):  d S(x)/dt + G(x, t) = 0  for the differential rows, G(x, t) = 0 for the
// algebraic ones. The time stepper (solvers/bdf2_integrator.hpp) owns the step: before each
// solve it hands over the new time level and the discrete derivative
//   dS/dt (t_new) = c0 S(x_new) + history,
// with c0 and history from its multistep formula; evaluate() then writes the residual of the
// step. S is the list of "storage" quantities (P H of every Reynolds cell, modal coordinates and
// velocities, ...), in an order the system defines.

#include "core/nonlinear_system.hpp"

#include <Eigen/Core>

namespace opshock {

class TransientSystem : public NonlinearSystem {
 public:
  // Number of storage quantities S.
  virtual int storage_size() const = 0;
  // S(x), sized storage_size().
  virtual Eigen::VectorXd storage(const Eigen::VectorXd& x) const = 0;

  // The time level of the next evaluate() and its discrete derivative coefficients.
  // With c0_per_s = 0 and a zero history the rows are the steady ones.
  virtual void set_time_level(double time_s, double c0_per_s,
                              const Eigen::VectorXd& history_per_s) = 0;

  // Absolute local-error tolerance of each unknown (its unit); 0 leaves the unknown out of
  // the step-size control. The stepper accepts a step when every controlled unknown's error
  // estimate e_i satisfies |e_i| <= atol_i + rtol |x_i|.
  virtual Eigen::VectorXd error_tolerance() const = 0;

  // Called with the state of every accepted step (e.g. to update history-dependent model
  // state such as impact memories). The default keeps nothing.
  virtual void accept_step(double time_s, const Eigen::VectorXd& x) {
    (void)time_s;
    (void)x;
  }
};

}  // namespace opshock
