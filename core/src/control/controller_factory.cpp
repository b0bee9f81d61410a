#include "ntvarm/control/controller_factory.hpp"

#include <cmath>
#include <functional>
#include <set>
#include <stdexcept>

#include "ntvarm/control/computed_torque.hpp"
#include "ntvarm/control/hold_controller.hpp"
#include "ntvarm/control/model_mismatch.hpp"
#include "ntvarm/control/pd_gravity.hpp"
#include "ntvarm/control/robot_mrac.hpp"
#include "ntvarm/control/self_tuning_computed_torque.hpp"
#include "ntvarm/control/slotine_li.hpp"
#include "ntvarm/control/variable_structure.hpp"

namespace ntvarm {

namespace {

// Reads typed values out of the map for one controller type, remembering which keys exist so that anything
// else in the map is reported.
class ParamReader {
 public:
  ParamReader(std::string type, const ControllerParams& params, std::size_t dof)
      : type_(std::move(type)), params_(params), dof_(static_cast<Eigen::Index>(dof)) {}

  const std::vector<double>* find(const std::string& key) {
    keys_.push_back(key);
    const auto it = params_.find(key);
    if (it == params_.end()) return nullptr;
    for (double v : it->second) {
      if (!std::isfinite(v)) fail(key, "has a non-finite value");
    }
    return &it->second;
  }

  void scalar(const std::string& key, double& out) {
    if (const auto* v = find(key)) {
      if (v->size() != 1) fail(key, "expects 1 value, got " + std::to_string(v->size()));
      out = (*v)[0];
    }
  }

  void flag(const std::string& key, bool& out) {
    double value = out ? 1.0 : 0.0;
    scalar(key, value);
    if (value != 0.0 && value != 1.0) fail(key, "expects 0 or 1");
    out = value == 1.0;
  }

  /// Sizes allowed: the listed ones.
  void vector(const std::string& key, Eigen::VectorXd& out, std::initializer_list<Eigen::Index> sizes) {
    if (const auto* v = find(key)) {
      bool ok = false;
      std::string allowed;
      for (Eigen::Index s : sizes) {
        ok = ok || static_cast<Eigen::Index>(v->size()) == s;
        allowed += (allowed.empty() ? "" : " or ") + std::to_string(s);
      }
      if (!ok) fail(key, "expects " + allowed + " values, got " + std::to_string(v->size()));
      out = Eigen::Map<const Eigen::VectorXd>(v->data(), static_cast<Eigen::Index>(v->size()));
    }
  }

  void gain(const std::string& key, Eigen::VectorXd& out) { vector(key, out, {1, dof_}); }

  void indices(const std::string& key, std::vector<std::size_t>& out) {
    if (const auto* v = find(key)) {
      out.clear();
      for (double x : *v) {
        if (x < 0.0 || x != std::floor(x)) fail(key, "expects non-negative whole numbers");
        out.push_back(static_cast<std::size_t>(x));
      }
    }
  }

  /// The controller's model: the given one, scaled or with replaced parameters.
  Model model(const Model& base) {
    Eigen::VectorXd scale, replaced;
    vector("parameter_scale", scale, {1, dof_});
    vector("model_parameters", replaced, {kParametersPerLink * dof_});
    if (scale.size() != 0 && replaced.size() != 0) {
      throw std::invalid_argument("make_controller(" + type_ +
                                  "): give parameter_scale or model_parameters, not both");
    }
    if (scale.size() != 0) return scale_inertial_parameters(base, scale);
    if (replaced.size() != 0) return with_inertial_parameters(base, replaced);
    return base;
  }

  Eigen::Index dof() const { return dof_; }

  /// Throws for any key of the map that no reader asked for.
  void finish() const {
    const std::set<std::string> known(keys_.begin(), keys_.end());
    for (const auto& [key, value] : params_) {
      if (!known.contains(key)) {
        std::string list;
        for (const auto& k : keys_) list += (list.empty() ? "" : ", ") + k;
        throw std::invalid_argument("make_controller(" + type_ + "): unknown parameter '" + key +
                                    "' (known: " + list + ")");
      }
    }
  }

  const std::vector<std::string>& keys() const { return keys_; }

  [[noreturn]] void fail_key(const std::string& key, const std::string& what) const { fail(key, what); }

 private:
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::invalid_argument("make_controller(" + type_ + "): parameter '" + key + "' " + what);
  }

  std::string type_;
  const ControllerParams& params_;
  Eigen::Index dof_;
  std::vector<std::string> keys_;
};

// `integration`: the code of control/adaptive_law_integration.hpp (0 previous_sample_euler, 1 implicit_euler,
// 2 exact_hold, 3 current_sample_euler).
void integration_code(ParamReader& r, AdaptiveLawIntegration& out) {
  double code = static_cast<double>(static_cast<int>(out));
  r.scalar("integration", code);
  try {
    out = adaptive_law_integration_from_code(code);
  } catch (const std::invalid_argument& e) {
    r.fail_key("integration", e.what());
  }
}

using Builder = std::function<std::unique_ptr<Controller>(ParamReader&, const Model&)>;

const std::vector<std::pair<std::string, Builder>>& builders() {
  static const std::vector<std::pair<std::string, Builder>> table = {
      {"pd_gravity",
       [](ParamReader& r, const Model& m) {
         PdGravityParams p;
         r.gain("kv", p.kv);
         r.gain("kp", p.kp);
         r.flag("damp_velocity_error", p.damp_velocity_error);
         const Model model = r.model(m);
         r.finish();
         return std::make_unique<PdGravity>(model, p);
       }},
      {"computed_torque",
       [](ParamReader& r, const Model& m) {
         ComputedTorqueParams p;
         r.gain("kv", p.kv);
         r.gain("kp", p.kp);
         const Model model = r.model(m);
         r.finish();
         return std::make_unique<ComputedTorque>(model, p);
       }},
      {"variable_structure",
       [](ParamReader& r, const Model& m) {
         VariableStructureParams p;
         r.gain("kv", p.kv);
         r.gain("kp", p.kp);
         r.scalar("alpha", p.alpha);
         r.scalar("c1", p.c1);
         Eigen::VectorXd phi = p.phi;
         r.vector("phi", phi, {3});
         p.phi = phi;
         r.scalar("boundary_layer", p.boundary_layer);
         const Model model = r.model(m);
         r.finish();
         return std::make_unique<VariableStructure>(model, p);
       }},
      {"robot_mrac",
       [](ParamReader& r, const Model& m) {
         RobotMracParams p;
         r.gain("kv", p.kv);
         r.gain("kp", p.kp);
         r.scalar("alpha", p.alpha);
         r.scalar("sigma_scale", p.sigma_scale);
         r.scalar("sigma_offset", p.sigma_offset);
         r.scalar("sigma_constant", p.sigma_constant);
         r.scalar("q_weight", p.q_weight);
         integration_code(r, p.integration);
         r.finish();
         return std::make_unique<RobotMrac>(m.dof(), p);
       }},
      {"slotine_li",
       [](ParamReader& r, const Model& m) {
         SlotineLiParams p;
         r.gain("lambda", p.lambda);
         r.gain("k", p.k);
         r.vector("gamma", p.gamma, {1, kParametersPerLink * r.dof()});
         r.scalar("sigma", p.sigma);
         r.scalar("nu", p.nu);
         r.vector("initial_parameters", p.initial_parameters, {kParametersPerLink * r.dof()});
         integration_code(r, p.integration);
         r.finish();
         return std::make_unique<SlotineLi>(m, p);
       }},
      {"self_tuning_computed_torque",
       [](ParamReader& r, const Model& m) {
         SelfTuningComputedTorqueParams p;
         r.gain("kv", p.kv);
         r.gain("kp", p.kp);
         r.indices("unknown_links", p.unknown_links);
         const auto* initial = r.find("initial_unknown_parameters");
         if (initial) {
           p.initial_unknown_parameters =
               Eigen::Map<const Eigen::VectorXd>(initial->data(), static_cast<Eigen::Index>(initial->size()));
         }
         r.flag("regularize_inertia", p.regularize_inertia);
         r.scalar("inertia_floor", p.inertia_floor);
         r.finish();
         return std::make_unique<SelfTuningComputedTorque>(m, p);  // checks the initial vector's size
       }},
      {"hold",
       [](ParamReader& r, const Model& m) {
         HoldParams p;
         r.gain("kv", p.kv);
         r.gain("kp", p.kp);
         r.finish();
         return std::make_unique<HoldController>(m, p);
       }},
  };
  return table;
}

const Builder& builder(const std::string& type) {
  for (const auto& [name, b] : builders()) {
    if (name == type) return b;
  }
  std::string list;
  for (const auto& name : controller_types()) list += (list.empty() ? "" : ", ") + name;
  throw std::invalid_argument("make_controller: unknown controller type '" + type + "' (known: " + list +
                              ")");
}

}  // namespace

std::vector<std::string> controller_types() {
  std::vector<std::string> names;
  for (const auto& entry : builders()) names.push_back(entry.first);
  return names;
}

std::unique_ptr<Controller> make_controller(const std::string& type, const Model& model,
                                            const ControllerParams& params) {
  if (model.dof() == 0) throw std::invalid_argument("make_controller(" + type + "): model has no joints");
  ParamReader reader(type, params, model.dof());
  return builder(type)(reader, model);
}

std::vector<std::string> controller_parameter_keys(const std::string& type) {
  // Run the builder on an empty map to collect the keys it asks for.
  const Model probe = [] {
    Model m;
    m.name = "probe";
    Link link;
    link.inertia.mass = 1.0;
    link.inertia.inertia_com = Mat3::Identity();
    m.links = {link};
    return m;
  }();
  const ControllerParams none;
  ParamReader reader(type, none, probe.dof());
  builder(type)(reader, probe);
  return reader.keys();
}

}  // namespace ntvarm
