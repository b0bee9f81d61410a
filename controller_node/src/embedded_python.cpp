#include "embedded_python.hpp"

#include <pybind11/embed.h>

#include <optional>

namespace ntvarm::controller {

namespace {

// Destroyed in reverse order at exit: the GIL is taken back first, then the interpreter finalized.
class EmbeddedPython {
 public:
  EmbeddedPython() { release_.emplace(); }

 private:
  pybind11::scoped_interpreter interpreter_{false};  // false: leave the process's signal handlers alone
  std::optional<pybind11::gil_scoped_release> release_;
};

}  // namespace

void ensure_embedded_python() {
  // Function-local: the interpreter is process-wide by nature, and this starts it only when a Python
  // controller is configured.
  static EmbeddedPython python;
  (void)python;
}

}  // namespace ntvarm::controller
