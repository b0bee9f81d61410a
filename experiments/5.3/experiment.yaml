# Section 5.3: "training" = the next task starts from the Theta the controller saved at the end of the last.
id: "5.3"
title: "Robot MRAC (5.27) on the two-link arm, without and with training"
figures: ["Fig. 5.3", "Fig. 5.4", "Fig. 5.5", "Fig. 5.6"]
plot: phase
kind: robot
scenario: tracking.yaml
runs:
  - {label: "task 1 (without training)", group: "without training"}
  - {label: "task 2 (trained on task 1)", group: "with training", initial_state_from: "task 1 (without training)"}
  - {label: "task 3 (trained on task 2)", group: "with training", initial_state_from: "task 2 (trained on task 1)"}
claims:
  - text: "training reduces the tracking error (max |e| of task 2 below task 1)"
    check: less
    runs: ["task 2 (trained on task 1)"]
    than: "task 1 (without training)"
    metric: max_abs_error
    expected: holds
  - text: "training significantly reduces the control torque (peak |tau| of task 2 below task 1)"
    check: less
    runs: ["task 2 (trained on task 1)"]
    than: "task 1 (without training)"
    metric: max_abs_torque
    expected: holds
  - text: "the tracking error stays bounded (below 0.25 rad of the 2 rad motion) in every task"
    check: bound
    value: 0.25
    expected: holds
