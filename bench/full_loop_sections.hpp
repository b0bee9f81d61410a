// The node set both full-loop benchmarks run (bench_loop --full in realtime, --full-lockstep in lockstep), as
// scenario sections: the adaptive law of the main job active, with the self-tuning computed torque of
// Section 7.5 (fed by the estimator) and PD plus gravity in shadow; the estimator every 10 steps; the
// recorder on every topic (zstd). The wire and the timing are each benchmark's.
#pragma once

#include <string>

namespace ntvarm::bench {

inline std::string full_loop_sections() {
  return "controller:\n"
         "  controllers:\n"
         "    - {name: adaptive, type: performance_adaptive}\n"
         "    - name: stct\n"
         "      type: self_tuning_computed_torque\n"
         "      params: {kv: 40, kp: 400, unknown_links: 1,\n"
         "               initial_unknown_parameters: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0]}\n"
         "    - {name: pd, type: pd_gravity, params: {kp: 400, kv: 40}}\n"
         "  active: adaptive\n"
         "  shadow: [stct, pd]\n"
         "  trajectory: {type: sine, frequency: 0.5, amplitude: 1, offset: 1}\n"
         "  estimate_latency_steps: 1\n"
         "estimator: {every: 10}\n"
         "recorder: {compression: zstd}\n";
}

}  // namespace ntvarm::bench
