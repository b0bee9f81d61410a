# Section 7.5: the self-tuning computed-torque controller (7.2), K_v = 40 I, K_p = 400 I, on the two-link arm
# with the parameters of link 2 unknown (starting at 0), estimated by the least-squares estimator node from the
# filtered regressor (7.57-7.69); q_d = 1 - cos(0.5 pi t). 1 kHz; an estimate every 10 steps, used one step
# after its stamp.
name: stct
robot: thesis2link
dt: 0.001
duration: 8
mode: lockstep
transient: 3.0
plant: {torque_limit: 1e300}  # no limit: the thesis states none
controller:
  controllers:
    - name: stct
      type: self_tuning_computed_torque
      params: {kv: 40, kp: 400, unknown_links: 1, initial_unknown_parameters: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0]}
  trajectory: {type: cosine, frequency: 0.5, amplitude: 1, offset: 0}
  estimate_latency_steps: 1
estimator:
  every: 10
