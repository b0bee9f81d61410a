# Section 5.3: the robot MRAC (5.27) on the Appendix A arm, q_d = 1 - cos(pi t), K_v = 40, K_p = 60,
# sigma = 0.001 sqrt(0.1 + q'^T q'), alpha = 0.001, Theta = 0. The thesis states no sampling rate for Chapter 5:
# 1 kHz. A task is 10 s (five periods of q_d), so a trained task starts where the last one ended.
name: mrac_tracking
robot: thesis2link
dt: 0.001
duration: 10
mode: lockstep
transient: 0
plant: {torque_limit: 1e7}
controller:
  controllers:
    - name: mrac
      type: robot_mrac
      params: {kv: 40, kp: 60, alpha: 0.001, sigma_scale: 0.001, sigma_offset: 0.1}
  trajectory: {type: cosine, frequency: 1, amplitude: 1, offset: 0}
