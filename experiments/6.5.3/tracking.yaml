# Section 6.5.3: q_d = 1 + sin(2 pi f t) on both joints, the adaptive law (6.12)-(6.13), K = 30 I,
# Lambda = 20 I, 1/alpha_g = 400, sigma = |q'|, alpha_m = alpha_v = 0.1 + 100 exp(-t/0.1), all initial values
# 0, 500 Hz.
name: tracking
robot: thesis2link
dt: 0.002
duration: 6
mode: lockstep
transient: 2.0
plant: {torque_limit: 1e300}  # no limit: the thesis states none
controller:
  controllers:
    - name: adaptive
      type: performance_adaptive
      params: {k: 30, lambda: 20, alpha_m: [0.1, 100, 0.1], alpha_v: [0.1, 100, 0.1], alpha_g: 0.0025, sigma_0: 0, sigma_1: 1}
  trajectory: {type: sine, frequency: 0.5, amplitude: 1, offset: 1}
