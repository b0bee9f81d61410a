# ntv compare: every manipulator controller of the thesis on the same conditions, as a sweep (the format:
# docs/sweeps.md): the conditions x the controllers. `ntv compare` runs it and writes league.md and
# league.html; `ntv sweep experiments/league/league.yaml` runs the same grid into sweep.csv.
name: league
title: "Controller league on the two-link arm (q_d = 1 + sin 2 pi f t, 1 kHz, Bullet plant over DDS)"
scenario: tracking.yaml
axes:
  - name: condition
    cases:
      - {name: slow, label: "slow f = 0.5"}
      - {name: fast, label: "fast f = 2", set: ["controller.trajectory.frequency=2"]}
      - {name: payload, label: "payload m2 5 -> 10 kg at 3 s", set: ["plant.payload_changes=[{time: 3.0, link: 1, mass: 10.0}]"]}
      - {name: noise, label: "noise +-0.01 rad, +-0.1 rad/s", set: ["plant.noise={type: uniform, q: 0.01, qd: 0.1}"]}
      # Through wire_node between the plant and the controller (lockstep: the delay is 5 steps of 1 ms).
      - {name: delay, label: "5 ms delay on the state", set: ["wire={relays: [{topic: ntvarm/joint_state, direction: state, impair: {delay: 5ms}}, {topic: ntvarm/joint_command, direction: command}]}"]}
      - {name: loss, label: "5 % loss both ways", set: ["wire={relays: [{topic: ntvarm/joint_state, direction: state, impair: {loss: 5%}}, {topic: ntvarm/joint_command, direction: command, impair: {loss: 5%}}]}"]}
  - name: controller
    cases:
      - label: "PD + gravity (4.1)"
        set: ["controller.controllers=[{name: c, type: pd_gravity, params: {kp: 400, kv: 40}}]"]
      - label: "computed torque, 20 % wrong model (4.3)"
        set: ["controller.controllers=[{name: c, type: computed_torque, params: {kp: 400, kv: 40, parameter_scale: 0.8}}]"]
      - label: "variable structure (4.4)"
        set: ["controller.controllers=[{name: c, type: variable_structure, params: {kp: 400, kv: 40}}]"]
      - label: "robot MRAC (5.27)"
        set: ["controller.controllers=[{name: c, type: robot_mrac, params: {kv: 40, kp: 60, alpha: 0.001}}]"]
      - label: "Slotine-Li (4.16-4.17)"
        set: ["controller.controllers=[{name: c, type: slotine_li}]"]
      - label: "performance-based adaptive (6.12-6.13)"
        set: ["controller.controllers=[{name: c, type: performance_adaptive, params: {k: 30, lambda: 20, alpha_m: [0.1, 100, 0.1], alpha_v: [0.1, 100, 0.1], alpha_g: 0.0025}}]"]
      - label: "self-tuning computed torque + LS estimator (7.2)"
        set: ["controller.controllers=[{name: c, type: self_tuning_computed_torque, params: {kv: 40, kp: 400, unknown_links: 1, initial_unknown_parameters: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0]}}]",
              "estimator={every: 10}"]
metrics:
  - {name: max_abs_error, path: tracking.max_abs_error, reduce: max}
  - {name: rms_error, path: tracking.rms_error, reduce: max}
  - {name: torque_rms, path: tracking.torque_rms, reduce: max}
  - {name: success, path: success}
plots:
  - {metric: max_abs_error, x: controller, y: condition}
