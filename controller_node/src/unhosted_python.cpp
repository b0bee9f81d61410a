#include "unhosted_python.hpp"

#include <filesystem>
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
                                                 const PythonControllerParams& params) {
  if (!std::filesystem::is_regular_file(params.module))
    throw std::invalid_argument("controller type python: module '" + params.module + "' is not a file");
  return std::make_unique<UnhostedPython>();
}

}  // namespace ntvarm::controller
