// The robust self-tuning computed-torque law (7.2):
//   tau = M^(q) psi + V^(q', q) q' + G^(q),   psi = q_d'' - Kv e' - Kp e,   e = q - q_d,
// with M^, V^, G^ evaluated at a parameter vector (10n, ordered as inertial_parameters()) that an estimator
// sets at run time. The links listed as unknown (by default the last, which carries the payload, Section 7.1)
// start from `initial_unknown_parameters` (zero, as in Section 7.5); the others come from the model.
// The law is evaluated through the regressor, Y(q, q', psi) p^, so that any parameter vector is usable,
// including non-physical ones (a zero mass with a non-zero first moment, which a Model cannot represent).
//
// Bad estimates: set_parameters() rejects a vector of the wrong size or with a non-finite entry, keeps the
// last good one and returns false (never throws: a broken estimator must not stop the control loop).
// Indefinite M^: an estimate can make M^(q) indefinite, and then the feedback Kv e' + Kp e acts with the
// wrong sign in some direction. With regularize_inertia (default) the symmetric M^ is replaced by the matrix
// with the same eigenvectors and eigenvalues max(lambda, inertia_floor). With the default floor 0 only
// negative eigenvalues are touched, so a zero estimate of link n still leaves M^_nn = 0: the controller has
// no model of that link and cannot hold it (Section 7.5 / NOTES); a positive floor gives that direction an
// inertia of `inertia_floor` instead (a weak PD action, not a model). Costs n + 2 regressor evaluations per
// update (one when regularize_inertia is off).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "ntvarm/config/field.hpp"
#include "ntvarm/control/controller.hpp"
#include "ntvarm/dynamics/data.hpp"
#include "ntvarm/model/model.hpp"

namespace ntvarm {

struct SelfTuningComputedTorqueParams {
  // Section 7.5's gains.
  Eigen::VectorXd kv = Eigen::VectorXd::Constant(1, 40.0);
  Eigen::VectorXd kp = Eigen::VectorXd::Constant(1, 400.0);
  /// Indices of the links whose parameters are estimated; empty = the last link.
  std::vector<std::size_t> unknown_links;
  /// Initial estimate of the unknown links' parameters (10 per unknown link, in the order of unknown_links);
  /// empty = zero.
  Eigen::VectorXd initial_unknown_parameters;
  bool regularize_inertia = true;
  double inertia_floor = 0.0;  // [kg m^2]

  template <class Archive>
  void Serialize(Archive* a) {
    using config::Shape;
    a->Visit(NTVARM_FIELD(kv)
                 .doc("velocity gain K_v (7.2)")
                 .unit("1/s")
                 .shape(Shape::one_or_per_joint)
                 .positive());
    a->Visit(NTVARM_FIELD(kp)
                 .doc("position gain K_p (7.2)")
                 .unit("1/s^2")
                 .shape(Shape::one_or_per_joint)
                 .positive());
    a->Visit(NTVARM_FIELD(unknown_links).doc("links whose parameters are estimated; empty: the last link"));
    a->Visit(NTVARM_FIELD(initial_unknown_parameters)
                 .doc("initial estimate, 10 per unknown link; empty: zero (Section 7.5)"));
    a->Visit(
        NTVARM_FIELD(regularize_inertia).doc("replace eigenvalues of M^ below inertia_floor by the floor"));
    a->Visit(NTVARM_FIELD(inertia_floor)
                 .doc("smallest eigenvalue of M^ with regularize_inertia")
                 .unit("kg m^2")
                 .non_negative());
  }
};

class SelfTuningComputedTorque final : public Controller {
 public:
  SelfTuningComputedTorque(const Model& model, const SelfTuningComputedTorqueParams& params = {});

  std::string type() const override { return "self_tuning_computed_torque"; }
  /// clear_adaptation returns the parameter vector to its initial value.
  void reset(const ControlInput& measured, bool clear_adaptation) override;
  Eigen::VectorXd update(const ControlInput& input) override;

  /// Accepts the full 10n vector or the unknown links' 10 k entries. Returns false (and keeps the last good
  /// parameters) for a wrong size or a non-finite entry; last_rejection() then says why.
  bool set_parameters(const Eigen::VectorXd& parameters);
  const Eigen::VectorXd& parameters() const { return parameters_; }
  const std::vector<std::size_t>& unknown_links() const { return unknown_links_; }
  std::size_t rejected_updates() const { return rejected_; }
  const std::string& last_rejection() const { return last_rejection_; }
  /// Whether the last update changed M^ (an eigenvalue was below the floor).
  bool last_update_regularized() const { return last_regularized_; }

  /// The adaptive state is the full parameter vector (10n); restore throws on a wrong size / non-finite
  /// value.
  Eigen::VectorXd adaptive_state() const override { return parameters_; }

  bool takes_parameter_estimates() const override { return true; }
  /// The full 10 n vector or the unknown links' 10 k entries.
  bool accepts_estimate_size(Eigen::Index size) const override;
  bool set_parameter_estimate(const Eigen::VectorXd& parameters, std::string& why) override;
  void restore_adaptive_state(const Eigen::VectorXd& state) override;

 private:
  Model model_;
  Data data_;
  Eigen::VectorXd kv_, kp_;
  std::vector<std::size_t> unknown_links_;
  bool regularize_;
  double floor_;
  Eigen::VectorXd initial_, parameters_;
  std::size_t rejected_ = 0;
  std::string last_rejection_;
  bool last_regularized_ = false;
};

}  // namespace ntvarm
