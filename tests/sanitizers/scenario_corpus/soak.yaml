# Soak (issue 9): 30 minutes of simulated time in lockstep at 1 kHz with the full node set -- plant, the
# controller with the thesis's adaptive law (6.12-6.13) driving and two shadow controllers, the estimator
# every 10 steps, the recorder and a wire with impairments -- while the launcher samples every node's memory
# (summary.json "memory", memory.csv). What a clean soak shows (tests/faults checks a 30 s version,
# Faults.ShortSoakAnswersEveryStepAndLosesNothingOnReliableTopics):
#  - the plant applied a command at every step and never held (commands_applied == steps, no hold episode),
#  - no lockstep timeout (missed_periods == 0) and no estimate timeout,
#  - summary.json "delivery": on every reliable keep-all topic the recorder got exactly what the nodes say they
#    published ("lost" 0; what the wire drops on purpose it never publishes, see wire_summary.json),
#  - every node's resident memory flat after start-up (memory.csv; scripts/plot_memory.py draws it).
# Short version: ntv launch scenarios/soak.yaml --set duration=60
name: soak
description: "30 min simulated, lockstep 1 kHz, full node set, wire: state delay 2 steps + 2 % loss + noise"
robot: thesis2link
dt: 0.001
duration: 1800
mode: lockstep
seed: 9
transient: 2.0
plant:
  hold_after: 20
controller:
  controllers:
    - {name: adaptive, type: performance_adaptive}
    - {name: pd, type: pd_gravity, params: {kp: 400, kv: 40}}
    - name: stct
      type: self_tuning_computed_torque
      params: {kv: 40, kp: 400, unknown_links: 1, initial_unknown_parameters: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0]}
  active: adaptive
  shadow: [pd, stct]
  trajectory: {type: sine, frequency: 0.5, amplitude: 1, offset: 1}
estimator:
  every: 10
recorder:
  compression: zstd
wire:
  relays:
    - topic: ntvarm/joint_state
      direction: state
      impair: {delay: 2steps, loss: 2%, noise_q: 0.001, noise_qd: 0.01}
    - topic: ntvarm/joint_command
      direction: command
      impair: {loss: 2%}
