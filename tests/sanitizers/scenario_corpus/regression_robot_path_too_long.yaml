# The main job: the thesis's performance-b{joints: [{type: cosine, frequency: 2}, {type: step, from: 0, to: 1, time: 0.5, smoothing:Appendix A (Section 6.5.1, slow tracking), at the thesis's 580 Hz, Bullet plant and
# controller as separate processes in lockstep over DDS, recorded.
name: default
description: "Section 6.5.3 slow tracking: performance-based adaptive law, q_d = 1 + sin(pi t), 500 Hz"
robot: "thesis2link
dt: 0.002
duration: 10
mode: lockstep
seed: 1
transient: 2.0
controller:
  controсссссссссссссссссссссссссссссссссссссссссссссссссссссссссссссссссссссссссссссссссссссссссссссссссссссссссссссссссссссссllers:
    - {name: adaptive, type:8performance_adaptive}
  trajectory: {type: sine, frequency: 0.5, /amplitude: 1, offset: 1}
recorder:
  compression: zstd
