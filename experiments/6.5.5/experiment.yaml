id: "6.5.5"
title: "Tracking in measurement noise (uniform +-0.1), slow f = 0.5 and fast f = 2"
figures: ["Fig. 6.7", "Fig. 6.8"]
plot: tracking
kind: robot
scenario: tracking.yaml
conditions:
  - {what: law integration, value: "previous-sample Euler: A_k = A_(k-1) + h (-sigma_(k-1) A_(k-1) - s_(k-1) zeta_(k-1)^T alpha^-1)", source: assumed,
     why: "6.4 says only that the integrals of (6.13) 'are implemented numerically'; this is a fixed-step Euler simulation of the sampled loop; the stability maps show current-sample Euler, implicit Euler and the exact hold"}
  - {what: plant, value: "Bullet btMultiBody (semi-implicit Euler), one step per control period, over DDS in lockstep", source: chosen,
     why: "the project's distributed plant; the in-process RK4 runs of the maps agree with it (docs/results/stability-maps.md)"}
  - {what: torque limit, value: "none", source: assumed, why: "the thesis states none"}
  - {what: sampling rate, value: "500 Hz", source: stated, why: "6.5.5: 'The system sampling rate is 500Hz'"}
  - {what: noise, value: "uniform on [-0.1, 0.1] on every q and q' channel, a new draw every control step", source: assumed,
     why: "6.5.5: 'white with uniform distribution [-.1, .1] (rad.)', sensors independent; the thesis does not say whether q' is measured or differenced: both get the same noise"}
  - {what: judging window, value: "t >= 2 s", source: chosen, why: "as 6.5.3; the whole-run figure is printed beside"}
runs:
  - {label: "slow, f = 0.5", set: ["controller.trajectory.frequency=0.5", "seed=65051"]}
  - {label: "fast, f = 2", set: ["controller.trajectory.frequency=2", "seed=65052"]}
claims:
  - text: "the robot deviates from the path because of the noise but the system stays stable (|e| < 1 rad after 2 s)"
    check: stable
    value: 1.0
    expected: holds
