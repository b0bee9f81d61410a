id: "6.5.3"
title: "Tracking q_d = 1 + sin(2 pi f t) at f = 0.5 (slow) and f = 2 (fast)"
figures: ["Fig. 6.4", "Fig. 6.5"]
plot: tracking
kind: robot
scenario: tracking.yaml
conditions:
  - {what: law integration, value: "previous-sample Euler: A_k = A_(k-1) + h (-sigma_(k-1) A_(k-1) - s_(k-1) zeta_(k-1)^T alpha^-1)", source: assumed,
     why: "6.4 says only that the integrals of (6.13) 'are implemented numerically'; this is a fixed-step Euler simulation of the sampled loop; the stability maps show current-sample Euler, implicit Euler and the exact hold"}
  - {what: plant, value: "Bullet btMultiBody (semi-implicit Euler), one step per control period, over DDS in lockstep", source: chosen,
     why: "the project's distributed plant; the in-process RK4 runs of the maps agree with it (docs/results/stability-maps.md)"}
  - {what: torque limit, value: "none", source: assumed, why: "the thesis states none"}
  - {what: judging window, value: "t >= 2 s", source: chosen,
     why: "Figs. 6.4-6.5 name no window; alpha(t) = 0.1 + 100 exp(-t/0.1) has settled long before; the whole-run figure is printed beside"}
settings:
  - name: stated
    label: "500 Hz, as stated"
    set: []
    conditions:
      - {what: sampling rate, value: "500 Hz", source: stated, why: "6.5.3: 'The system sampling rate is 500Hz'"}
  - name: sufficient
    label: "2 kHz"
    set: ["dt=0.0005"]
    conditions:
      - {what: sampling rate, value: "2 kHz", source: chosen, why: "the in-process stability map (previous-sample Euler) holds from 1.41 kHz on; 2 kHz is the next round rate: docs/results/stability-maps.md"}
runs:
  - {label: "slow, f = 0.5", set: ["controller.trajectory.frequency=0.5"]}
  - {label: "fast, f = 2", set: ["controller.trajectory.frequency=2"]}
claims:
  - text: "slow and fast tracking both stay close to q_d (|e| < 0.1 rad after 2 s) at the stated 500 Hz"
    setting: stated
    check: stable
    value: 0.1
    expected: fails  # the fast case diverges at t = 0.75 s
    band: [10.0, .inf]
  - text: "slow tracking: |e| < 0.1 rad after 2 s at the stated 500 Hz"
    setting: stated
    check: stable
    runs: ["slow, f = 0.5"]
    value: 0.1
    expected: holds
  - text: "slow and fast tracking both stay close to q_d (|e| < 0.1 rad after 2 s) at 2 kHz"
    setting: sufficient
    check: stable
    value: 0.1
    expected: holds
