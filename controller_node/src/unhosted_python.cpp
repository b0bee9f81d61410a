#include "unhosted_python.hpp"

#include <stdexcept>

namespace ntvarm::controller {

namespace {

class UnhostedPython final : public Controller {
 public:
  std::string type() const override { return "python"; }
  void reset(const ControlInput&, bool) override {}
  Eigen::VectorXd update(const ControlInput&) override {
    throw std::logic_error("controller type python runs only in the controller node (embedded interpreter)");
  }
};

}  // namespace

std::unique_ptr<Controller> make_unhosted_python(const Model& /*model*/,
                                                 const PythonControllerParams& /*params*/) {
  return std::make_unique<UnhostedPython>();
}

}  // namespace ntvarm::controller
