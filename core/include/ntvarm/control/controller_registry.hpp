// The controller types the project knows, each registered once with its declared parameters (a struct with a
// Serialize, config/field.hpp), a factory, its capabilities and a one-line description. Everything that
// builds, checks or documents a controller by name (the controller node, the launcher's scenario check,
// `ntv describe`, Python) goes through a ControllerRegistry.
//
// core_controllers() holds every controller of core/src/control: each source there registers its type with
// NTVARM_REGISTER_CONTROLLER (the build collects them, so adding a controller touches no list). A caller can
// add types of its own (a test, a node's test-only types) to a copy.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ntvarm/config/field.hpp"
#include "ntvarm/config/param_map.hpp"
#include "ntvarm/control/controller.hpp"
#include "ntvarm/model/model.hpp"

namespace ntvarm {

using ControllerParams = config::ParamMap;

struct ControllerCapabilities {
  bool adaptive_state = false;             // exports and restores an adaptive state ("training", Section 5.3)
  bool takes_parameter_estimates = false;  // uses the estimator node's parameter estimates (Chapter 7)
  bool uses_model = true;                  // needs the robot's dynamic model (false: a model-free law)
};

/// A controller type's declared parameters, type-erased.
class ControllerParamsBase {
 public:
  virtual ~ControllerParamsBase() = default;
  virtual void visit(config::FieldVisitor& archive) = 0;
  virtual std::unique_ptr<ControllerParamsBase> clone() const = 0;
};

template <class Params>
class DeclaredParams final : public ControllerParamsBase {
 public:
  Params value;
  void visit(config::FieldVisitor& archive) override { value.Serialize(&archive); }
  std::unique_ptr<ControllerParamsBase> clone() const override {
    return std::make_unique<DeclaredParams>(*this);
  }
};

struct ControllerRegistration {
  std::string type;
  std::string doc;  // one line
  ControllerCapabilities capabilities;
  std::function<std::unique_ptr<ControllerParamsBase>()> default_params;
  /// Throws std::invalid_argument for parameters the law refuses (beyond what the declaration checks).
  std::function<std::unique_ptr<Controller>(const Model&, const ControllerParamsBase&)> make;
};

/// The registration of a type whose parameters are `Params` (default-constructed: the defaults).
template <class Params>
ControllerRegistration make_registration(
    std::string type, std::string doc, ControllerCapabilities capabilities,
    std::function<std::unique_ptr<Controller>(const Model&, const Params&)> make) {
  ControllerRegistration r;
  r.type = std::move(type);
  r.doc = std::move(doc);
  r.capabilities = capabilities;
  r.default_params = [] { return std::make_unique<DeclaredParams<Params>>(); };
  r.make = [make = std::move(make)](const Model& model, const ControllerParamsBase& params) {
    return make(model, dynamic_cast<const DeclaredParams<Params>&>(params).value);
  };
  return r;
}

class ControllerRegistry {
 public:
  /// Throws std::invalid_argument when the type is already registered or a field is missing.
  void add(ControllerRegistration registration);

  std::vector<std::string> types() const;
  const ControllerRegistration* find(const std::string& type) const;
  /// Throws std::invalid_argument naming the known types.
  const ControllerRegistration& at(const std::string& type) const;

  /// The type's parameters: its defaults overwritten by `params`, checked against the declaration (sizes for
  /// a robot of `dof` joints; 0: sizes not checked). Throws config::ParamError naming the key.
  std::unique_ptr<ControllerParamsBase> read_params(const std::string& type, const ControllerParams& params,
                                                    std::size_t dof) const;
  /// read_params, then the factory. Throws std::invalid_argument (a ParamError for a bad key).
  std::unique_ptr<Controller> make(const std::string& type, const Model& model,
                                   const ControllerParams& params = {}) const;
  /// The parameter names of a type, in declaration order.
  std::vector<std::string> parameter_keys(const std::string& type) const;

 private:
  std::vector<ControllerRegistration> entries_;
};

/// Every controller of core/src/control.
ControllerRegistry core_controllers();

}  // namespace ntvarm

/// In a controller's source file: `NTVARM_REGISTER_CONTROLLER(pd_gravity) { return
/// make_registration<...>(...); }` defines the function that core_controllers() calls (core/CMakeLists.txt
/// collects the names).
#define NTVARM_REGISTER_CONTROLLER(name) ::ntvarm::ControllerRegistration ntvarm_register_controller_##name()
