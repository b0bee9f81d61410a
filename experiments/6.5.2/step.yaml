# Sections 6.5.1-6.5.2: step from q = 0 to q_d = 45 degrees on both joints, the adaptive law (6.12)-(6.13), K = 30 I,
# Lambda = 20 I, alpha_g = 0.0025, sigma = |q'|, all initial values 0, 500 Hz (implied by Section 6.4, not
# stated for 6.5.1-6.5.2). The torque limit is lifted: the thesis states none.
name: step
robot: thesis2link
dt: 0.002
duration: 3
mode: lockstep
transient: 1.0
plant: {torque_limit: 1e300}  # no limit: the thesis states none
controller:
  controllers:
    - name: adaptive
      type: performance_adaptive
      params: {k: 30, lambda: 20, alpha_m: 1, alpha_v: 1, alpha_g: 0.0025, sigma_0: 0, sigma_1: 1}
  trajectory: {type: hold, value: 0.7853981633974483}
