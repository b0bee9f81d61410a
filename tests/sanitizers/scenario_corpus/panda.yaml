name: panda
robot: ../../../robots/panda.urdf
dt: 0.001
duration: 2
controller:
  controllers:
    - {name: ct, type: computed_torque, params: {kp: 100, kv: 20}}
  trajectory: {type: minimum_jerk, from: 0, to: 0.5, start: 0, duration: 1}
