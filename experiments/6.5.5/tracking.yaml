# Section 6.5.5: q_d = 1 - cos(f pi t), measurement noise uniform on [-0.1, 0.1] (rad, and rad/s) on every
# channel, independent, the law (6.29)-(6.30) with sigma = 0.001 + |q'_n|, otherwise as 6.5.3, 500 Hz.
name: noise
robot: thesis2link
dt: 0.002
duration: 8
mode: lockstep
transient: 2.0
seed: 65051
plant:
  torque_limit: 1e300  # no limit: the thesis states none
  noise: {type: uniform, q: 0.1, qd: 0.1}
controller:
  controllers:
    - name: adaptive
      type: performance_adaptive
      params: {k: 30, lambda: 20, alpha_m: [0.1, 100, 0.1], alpha_v: [0.1, 100, 0.1], alpha_g: 0.0025, sigma_0: 0.001, sigma_1: 1}
  trajectory: {type: cosine, frequency: 0.5, amplitude: 1, offset: 0}
