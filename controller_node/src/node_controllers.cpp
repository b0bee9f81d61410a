#include "ntvarm/controller/node_controllers.hpp"

#include <limits>
#include <stdexcept>

#include "ntvarm/control/model_mismatch.hpp"
#include "ntvarm/control/pd_gravity.hpp"
#include "unhosted_python.hpp"

namespace ntvarm::controller {

namespace {

// Behaves like the controller it wraps for `after` updates, then returns NaN: a stand-in for a law that
// breaks down (a diverging adaptation, a division by a vanishing estimate) in the middle of a run.
class NanAfter final : public Controller {
 public:
  NanAfter(std::unique_ptr<Controller> inner, std::uint64_t after)
      : inner_(std::move(inner)), after_(after) {}
  std::string type() const override { return "nan_after"; }
  void reset(const ControlInput& measured, bool clear_adaptation) override {
    inner_->reset(measured, clear_adaptation);
  }
  Eigen::VectorXd update(const ControlInput& input) override {
    Eigen::VectorXd tau = inner_->update(input);
    if (updates_++ >= after_) tau.setConstant(std::numeric_limits<double>::quiet_NaN());
    return tau;
  }

 private:
  std::unique_ptr<Controller> inner_;
  std::uint64_t after_;
  std::uint64_t updates_ = 0;
};

struct NanAfterParams {
  std::uint64_t after = 0;
  PdGravityParams law;
  ModelMismatch model;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(NTVARM_FIELD(after).doc("updates before the torques turn NaN"));
    law.Serialize(a);
    model.Serialize(a);
  }
};

}  // namespace

ControllerRegistry node_controller_registry(bool allow_test_types, const PythonLawFactory& python) {
  ControllerRegistry registry = core_controllers();
  registry.add(make_registration<PythonControllerParams>(
      "python", "a control law written in Python, run by the controller node's embedded interpreter", {},
      python ? python : PythonLawFactory(make_unhosted_python)));
  if (allow_test_types) {
    registry.add(make_registration<NanAfterParams>(
        "nan_after", "test only: pd_gravity whose torques turn NaN after `after` updates", {},
        [](const Model& m, const NanAfterParams& p) {
          return std::make_unique<NanAfter>(std::make_unique<PdGravity>(p.model.apply(m), p.law), p.after);
        }));
  }
  return registry;
}

std::vector<std::string> node_controller_types(bool allow_test_types) {
  return node_controller_registry(allow_test_types).types();
}

std::unique_ptr<Controller> make_node_controller(const std::string& type, const Model& model,
                                                 const ControllerParams& params, bool allow_test_types,
                                                 const PythonLawFactory& python) {
  if (type == "nan_after" && !allow_test_types) {
    throw std::invalid_argument("controller type nan_after is a test-only type (enable test controllers)");
  }
  return node_controller_registry(allow_test_types, python).make(type, model, params);
}

}  // namespace ntvarm::controller
