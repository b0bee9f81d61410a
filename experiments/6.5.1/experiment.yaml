id: "6.5.1"
title: "Step responses for 1/alpha_m = 1/alpha_v in {10, 2, 1, 0.5, 0.1}"
figures: ["Fig. 6.2"]
plot: step_family
kind: robot
scenario: step.yaml
conditions:
  - {what: law integration, value: "previous-sample Euler: A_k = A_(k-1) + h (-sigma_(k-1) A_(k-1) - s_(k-1) zeta_(k-1)^T alpha^-1)", source: assumed,
     why: "6.4 says only that the integrals of (6.13) 'are implemented numerically'; this is a fixed-step Euler simulation of the sampled loop; the stability maps show current-sample Euler, implicit Euler and the exact hold"}
  - {what: plant, value: "Bullet btMultiBody (semi-implicit Euler), one step per control period, over DDS in lockstep", source: chosen,
     why: "the project's distributed plant; the in-process RK4 runs of the maps agree with it (docs/results/stability-maps.md)"}
  - {what: torque limit, value: "none", source: assumed, why: "the thesis states none"}
  - {what: judging window, value: "t >= 1 s", source: chosen,
     why: "Fig. 6.2 names no window; a diverging run leaves the 45 degree step by orders of magnitude, a slowly adapting one (1/alpha = 0.1: 0.17 rad at 1 s) stays inside; the whole-run figure is printed beside"}
settings:
  - name: implied
    label: "500 Hz, implied by 6.4"
    set: []
    conditions:
      - {what: sampling rate, value: "500 Hz", source: implied, why: "6.4: 'In practice, the system sampling rate is limited, usually less than 500 samples per second. In our simulation, we find that this significantly limits our choice of alpha.' 6.5.1 and 6.5.2 state no rate (6.5.3 and 6.5.5 state 500 Hz)"}
  - name: implicit
    label: "500 Hz, implicit Euler"
    set: ["controller.controllers[0].params.integration=implicit_euler"]
    conditions:
      - {what: sampling rate, value: "500 Hz", source: implied, why: "6.4: 'In practice, the system sampling rate is limited, usually less than 500 samples per second. In our simulation, we find that this significantly limits our choice of alpha.' 6.5.1 and 6.5.2 state no rate (6.5.3 and 6.5.5 state 500 Hz)"}
      - {what: law integration, value: "implicit Euler: A_k = (A_(k-1) - h s_k zeta_k^T alpha^-1) / (1 + h sigma_k)", source: chosen,
         why: "the other reading of 'implemented numerically' that the maps show stable at 500 Hz for 1/alpha <= 1"}
  - name: sufficient
    label: "4 kHz"
    set: ["dt=0.00025"]
    conditions:
      - {what: sampling rate, value: "4 kHz", source: chosen, why: "the lowest rate of the in-process stability map (previous-sample Euler) from which every step of the family holds: docs/results/stability-maps.md"}
runs:
  - {label: "1/alpha = 10", set: ["controller.controllers[0].params.alpha_m=0.1", "controller.controllers[0].params.alpha_v=0.1"]}
  - {label: "1/alpha = 2", set: ["controller.controllers[0].params.alpha_m=0.5", "controller.controllers[0].params.alpha_v=0.5"]}
  - {label: "1/alpha = 1", set: ["controller.controllers[0].params.alpha_m=1", "controller.controllers[0].params.alpha_v=1"]}
  - {label: "1/alpha = 0.5", set: ["controller.controllers[0].params.alpha_m=2", "controller.controllers[0].params.alpha_v=2"]}
  - {label: "1/alpha = 0.1", set: ["controller.controllers[0].params.alpha_m=10", "controller.controllers[0].params.alpha_v=10"]}
claims:
  - text: "every step response of the family is stable (|e| < 0.785 rad, the step, after 1 s) at 500 Hz (implied)"
    setting: implied
    check: stable
    value: 0.785
    expected: fails  # 1/alpha = 10, 2 and 1 diverge within 30 ms
    band: [10.0, .inf]
  - text: "1/alpha = 0.5 and 0.1 are stable at 500 Hz (implied)"
    setting: implied
    check: stable
    runs: ["1/alpha = 0.5", "1/alpha = 0.1"]
    value: 0.785
    expected: holds
  - text: "at 500 Hz with implicit Euler, 1/alpha = 1, 0.5 and 0.1 are stable"
    setting: implicit
    check: stable
    runs: ["1/alpha = 1", "1/alpha = 0.5", "1/alpha = 0.1"]
    value: 0.785
    expected: holds
  - text: "every step response of the family is stable (|e| < 0.785 rad after 1 s) at 4 kHz (the map's sufficient rate)"
    setting: sufficient
    check: stable
    value: 0.785
    expected: holds
