// Lockstep pauses the plant's configuration names: the launcher puts one at each step where a scenario's
// fault acts (a node killed, a node restarted), so that the fault lands at exactly that step however fast
// the loop runs. The plant stops before the step (state k not yet published: every state before it was
// answered), reports paused at step k in PlantStatus and waits for a SIM_RESUME; before it goes on, its
// endpoints match the new incarnation of every node restarted during the pause.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ntvarm/config/field.hpp"

namespace ntvarm::plant {

struct StepPause {
  std::uint64_t step = 0;
  std::vector<std::string> rejoin;
  std::vector<std::string> stops;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(NTVARM_FIELD(step)
                 .doc("pause before this step (state not yet published) until a SIM_RESUME")
                 .unit("steps")
                 .required());
    a->Visit(NTVARM_FIELD(rejoin).doc(
        "nodes started anew during the pause: before the step the state writer matched their new reader "
        "and the command reader their new writer (those of them named in state_readers, command_writers), "
        "told apart from the dead incarnation by participant"));
    a->Visit(NTVARM_FIELD(stops).doc(
        "nodes the launcher stops at this pause: until a pause's rejoin names them again, a step whose "
        "command they would send is not waited for past lockstep_timeout (a missed period), and if none "
        "does, the run fails there"));
  }
};

}  // namespace ntvarm::plant
