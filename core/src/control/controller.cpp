#include "ntvarm/control/controller.hpp"

#include <stdexcept>

namespace ntvarm {

void Controller::restore_adaptive_state(const Eigen::VectorXd& state) {
  if (state.size() != 0) {
    throw std::invalid_argument(type() + ": has no adaptive state to restore");
  }
}

}  // namespace ntvarm
