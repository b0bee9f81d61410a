id: "6.5.5"
title: "Tracking in measurement noise (uniform +-0.1), slow f = 0.5 and fast f = 2"
figures: ["Fig. 6.7", "Fig. 6.8"]
plot: tracking
kind: robot
scenario: tracking.yaml
runs:
  - {label: "slow, f = 0.5", set: ["controller.trajectory.frequency=0.5", "seed=65051"]}
  - {label: "fast, f = 2", set: ["controller.trajectory.frequency=2", "seed=65052"]}
claims:
  - text: "the robot deviates from the path because of the noise but the system stays stable (|e| < 1 rad after 2 s)"
    check: stable
    value: 1.0
    expected: holds
