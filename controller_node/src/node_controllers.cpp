#include "ntvarm/controller/node_controllers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include "ntvarm/control/performance_adaptive.hpp"

namespace ntvarm::controller {

namespace {

bool factory_has(const std::string& type) {
  const auto types = controller_types();
  return std::find(types.begin(), types.end(), type) != types.end();
}

// Reads the keys of one type out of the map and reports anything left over.
class Keys {
 public:
  Keys(std::string type, const ControllerParams& params) : type_(std::move(type)), params_(params) {
    for (const auto& [key, values] : params_) {
      for (double v : values) {
        if (!std::isfinite(v)) fail(key, "has a non-finite value");
      }
    }
  }

  const std::vector<double>* get(const std::string& key, std::initializer_list<std::size_t> sizes) {
    known_.insert(key);
    const auto it = params_.find(key);
    if (it == params_.end()) return nullptr;
    if (std::find(sizes.begin(), sizes.end(), it->second.size()) == sizes.end()) {
      std::string allowed;
      for (std::size_t s : sizes) allowed += (allowed.empty() ? "" : " or ") + std::to_string(s);
      fail(key, "expects " + allowed + " values, got " + std::to_string(it->second.size()));
    }
    return &it->second;
  }

  void scalar(const std::string& key, double& out) {
    if (const auto* v = get(key, {1})) out = (*v)[0];
  }

  void diagonal(const std::string& key, std::size_t n, Eigen::MatrixXd& out) {
    if (const auto* v = get(key, {1, n})) {
      const auto size = static_cast<Eigen::Index>(n);
      out = Eigen::MatrixXd::Identity(size, size);
      if (v->size() == 1) {
        out *= v->front();
      } else {
        out.diagonal() = Eigen::Map<const Eigen::VectorXd>(v->data(), size);
      }
    }
  }

  void weight(const std::string& key, AdaptationWeight& out) {
    if (const auto* v = get(key, {1, 3})) {
      out =
          v->size() == 1 ? AdaptationWeight::constant((*v)[0]) : AdaptationWeight{(*v)[0], (*v)[1], (*v)[2]};
    }
  }

  /// The map without the keys read so far (to pass on to a wrapped type).
  ControllerParams rest() const {
    ControllerParams out;
    for (const auto& [key, values] : params_) {
      if (!known_.contains(key)) out[key] = values;
    }
    return out;
  }

  void finish() const {
    for (const auto& [key, values] : params_) {
      if (!known_.contains(key)) {
        std::string list;
        for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
        throw std::invalid_argument("controller type " + type_ + ": unknown parameter '" + key +
                                    "' (known: " + list + ")");
      }
    }
  }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::invalid_argument("controller type " + type_ + ": parameter '" + key + "' " + what);
  }

 private:
  std::string type_;
  const ControllerParams& params_;
  std::set<std::string> known_;
};

std::unique_ptr<Controller> make_performance_adaptive(const Model& model, const ControllerParams& params) {
  const std::size_t n = model.dof();
  Keys keys("performance_adaptive", params);
  PerformanceAdaptiveParams p;
  keys.diagonal("k", n, p.K);
  keys.diagonal("lambda", n, p.Lambda);
  keys.weight("alpha_m", p.alpha_m);
  keys.weight("alpha_v", p.alpha_v);
  keys.weight("alpha_g", p.alpha_g);
  keys.scalar("sigma_0", p.sigma_0);
  keys.scalar("sigma_1", p.sigma_1);
  double integration = 0.0;
  keys.scalar("integration", integration);
  try {
    p.integration = adaptive_law_integration_from_code(integration);
  } catch (const std::invalid_argument& e) {
    keys.fail("integration", e.what());
  }
  keys.scalar("zeta_reference", p.zeta_reference);
  keys.scalar("torque_limit", p.torque_limit);
  if (const auto* a = keys.get("initial_A", {n * (n + n * n + 1)})) {
    p.initial_A = Eigen::Map<const Eigen::MatrixXd>(a->data(), static_cast<Eigen::Index>(n),
                                                    static_cast<Eigen::Index>(n + n * n + 1));
  }
  keys.finish();
  return std::make_unique<PerformanceAdaptive>(model, p);
}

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

std::unique_ptr<Controller> make_nan_after(const Model& model, const ControllerParams& params) {
  Keys keys("nan_after", params);
  double after = 0.0;
  keys.scalar("after", after);
  if (after < 0.0 || after != std::floor(after)) keys.fail("after", "expects a non-negative whole number");
  return std::make_unique<NanAfter>(make_controller("pd_gravity", model, keys.rest()),
                                    static_cast<std::uint64_t>(after));
}

}  // namespace

std::vector<std::string> node_controller_types(bool allow_test_types) {
  std::vector<std::string> types = controller_types();
  if (!factory_has("performance_adaptive")) types.push_back("performance_adaptive");
  if (allow_test_types) types.push_back("nan_after");
  return types;
}

std::unique_ptr<Controller> make_node_controller(const std::string& type, const Model& model,
                                                 const ControllerParams& params, bool allow_test_types) {
  if (type == "performance_adaptive" && !factory_has(type)) return make_performance_adaptive(model, params);
  if (type == "nan_after") {
    if (!allow_test_types) {
      throw std::invalid_argument("controller type nan_after is a test-only type (enable test controllers)");
    }
    return make_nan_after(model, params);
  }
  if (!factory_has(type)) {
    std::string list;
    for (const auto& t : node_controller_types(allow_test_types)) list += (list.empty() ? "" : ", ") + t;
    throw std::invalid_argument("unknown controller type '" + type + "' (known: " + list + ")");
  }
  return make_controller(type, model, params);
}

}  // namespace ntvarm::controller
