# Base scenario of the sweep tests: the Appendix A arm tracking q_d = 1 + sin(pi t) under PD + gravity from
# q = q_d(0) = 1, lockstep at 500 Hz for 0.6 s (short: a point costs mostly its start-up).
name: sweep_test
robot: thesis2link
dt: 0.002
duration: 0.6
mode: lockstep
transient: 0.2
seed: 1
plant: {q0: [1, 1]}
controller:
  controllers:
    - {name: c, type: pd_gravity, params: {kp: 400, kv: 40}}
  trajectory: {type: sine, frequency: 0.5, amplitude: 1, offset: 1}
