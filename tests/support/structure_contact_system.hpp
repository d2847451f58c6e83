#pragma once
// A modal structure with its unilateral contacts under a shock, without an air bearing: the
// suspension's modal rows (models/modal_structure.hpp) and the contact rows of
// models/suspension_contacts.hpp, as the shock step assembles them (models/shock_system.hpp),
//   R_q,i = dq_i/dt - v_i
//   R_v,i = dv_i/dt + 2 zeta_i omega_i v_i + omega_i^2 q_i - Gamma_i a(t) + sum_k dc_k/dq_i h_k
//   R_h,k = h_k - (N_k(c_k, dc_k/dt) - k_lin,k c_k - h_rest,k),
// unknowns (q, v, h). Whatever else holds the structure (an air bearing's stiffness, a disk)
// is part of its linear model. Test support, not a model of the product: it checks the contact
// laws and their coupling to the modes on lumped structures against independent integrations.

#include "core/jacobian_block.hpp"
#include "core/transient_system.hpp"
#include "models/modal_structure.hpp"
#include "models/shock_pulse.hpp"
#include "models/suspension_contacts.hpp"

#include <Eigen/Core>

namespace opshock::test_support {

class StructureContactSystem final : public TransientSystem {
 public:
  // Referenced, not copied; `contacts` built on `structure`'s points. Displacement tolerance of
  // the step control at every point of the structure.
  StructureContactSystem(const ModalStructure& structure, const SuspensionContacts& contacts,
                         const ShockPulse& pulse, double displacement_tolerance_m);

  int size() const override { return 2 * modes_ + contacts_.size(); }
  void declare_pattern(SparsityPatternBuilder& pattern) const override;
  void bind_jacobian(const CscMatrix& jacobian) override;
  void evaluate(const TimeLevel& level, const Eigen::VectorXd& x, Eigen::VectorXd& residual,
                CscMatrix* jacobian) const override;
  Eigen::VectorXd unknown_scale() const override;
  Eigen::VectorXd residual_scale() const override;
  int storage_size() const override { return 2 * modes_; }
  Eigen::VectorXd storage(const Eigen::VectorXd& x) const override { return x.head(2 * modes_); }
  // The modal coordinates at the tolerance that gives each point `displacement_tolerance_m`.
  Eigen::VectorXd error_tolerance() const override;

  int contacts_offset() const { return 2 * modes_; }
  // The structure's point displacements and the contacts' states at x.
  Eigen::VectorXd point_displacements(const Eigen::VectorXd& x) const;
  SuspensionContacts::State contact_state(int k, const Eigen::VectorXd& x) const;

 private:
  const ModalStructure& structure_;
  const SuspensionContacts& contacts_;
  const ShockPulse& pulse_;
  int modes_ = 0;
  double tolerance_m_ = 0.0;
  // The modal rows' own entries and the contacts' (contact_entries in the .cpp), bound to the
  // matrix once per pattern.
  JacobianBlock structure_block_, contact_block_;
};

}  // namespace opshock::test_support
