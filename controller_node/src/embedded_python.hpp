// The controller node's embedded Python interpreter (pybind11 embed). CPython allows one interpreter per
// process and cannot be restarted once finalized (numpy refuses a second initialization), so the node keeps
// one for its whole life: started by the first Python controller, finalized at exit.
#pragma once

namespace ntvarm::controller {

/// Starts the interpreter on first use (thread-safe) and leaves the GIL released, so that whichever thread
/// runs a controller (the node's loop, DDS's receive thread in realtime mode) takes it with
/// pybind11::gil_scoped_acquire. Call it from the thread that will also exit the process (the main thread).
void ensure_embedded_python();

}  // namespace ntvarm::controller
