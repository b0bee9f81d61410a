# The main job: the thesis's performance-based adaptive law (6.12-6.13) tracking q_d = 1 + sin(2 pi 0.5 t) on
# the two-link arm of Appendix A (Section 6.5.3, slow tracking), at the thesis's 500 Hz, Bullet plant and
# controller as separate processes in lockstep over DDS, recorded.
name: default
description: "Section 6.5.3 slow tracking: performance-based adaptive law, q_d = 1 + sin(pi t), 500 Hz"
robot: thesis2link
dt: 0.002
duration: 10
mode: lockstep
seed: 1
transient: 2.0
controller:
  controllers:
    - {name: adaptive, type: performance_adaptive}
  trajectory: {type: sine, frequency: 0.5, amplitude: 1, offset: 1}
recorder:
  compression: zstd
? [a, b]
: 1
