name: plant_and_faults
robot: thesis2link
dt: 0.002
duration: 4
mode: realtime
seed: 3
transient: 1
plant:
  q0: [0.1, -0.2]
  qd0: [0, 0]
  torque_limit: [200, 100]
  hold_after: 5
  hold_mode: zero
  noise: {type: gaussian, q: 0.001, qd: 0.01}
  payload_changes: [{time: 2.0, link: 1, mass: 10}]
  disturbances: [{start: 1.0, stop: 2.0, frequency: 1.5, amplitude: [1.0, 0.0]}]
controller:
  controllers:
    - {name: pd, type: pd_gravity, params: {kp: 400, kv: [40, 30]}}
    - {name: adaptive, type: robot_mrac}
  active: pd
  blend_steps: 10
  trajectory: {joints: [{type: cosine, frequency: 2}, {type: step, from: 0, to: 1, time: 0.5, smoothing: 0.1}]}
  switches: [{controller: adaptive, at_step: 500, blend_steps: 50}]
estimator: {every: 5, method: qr, unknown_links: [1], planar: true}
recorder: {topics: "ntvarm/joint_.*", compression: lz4}
supervise: {restart: [controller], max_restarts: 2, tolerate: [estimator, recorder]}
faults:
  - {kill: controller, at: 1.0, signal: TERM}
  - {kill: estimator, at: 2.0}
