# The README's tour: the Appendix A arm in realtime at 500 Hz for a minute, three hosted controllers to switch
# between with `ntv switch`, a wire_node (no impairment until `ntv wire set`), a recorder and the live view
# (http://127.0.0.1:8765/, or Foxglove on ws://127.0.0.1:8765). Run it on a fixed domain so the other
# commands find it:
#   build/bin/ntv launch scenarios/tour.yaml --domain 7
#   build/bin/ntv switch --domain 7 ct --blend 50
#   build/bin/ntv wire set --domain 7 state delay=4ms jitter=1ms loss=2%
name: tour
description: "Live switching and wire impairments on the two-link arm (realtime, 500 Hz)"
robot: thesis2link
dt: 0.002
duration: 60
mode: realtime
seed: 1
transient: 2.0
controller:
  controllers:
    - {name: adaptive, type: performance_adaptive}
    - {name: ct, type: computed_torque, params: {kp: 400, kv: 40}}
    - {name: pd, type: pd_gravity, params: {kp: 400, kv: 40}}
  trajectory: {type: sine, frequency: 0.5, amplitude: 1, offset: 1}
wire:
  relays:
    - {topic: ntvarm/joint_state, direction: state}
    - {topic: ntvarm/joint_command, direction: command}
recorder:
  compression: zstd
viz: {port: 8765}
