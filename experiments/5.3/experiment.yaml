# Section 5.3: "training" = the next task starts from the Theta the controller saved at the end of the last.
id: "5.3"
title: "Robot MRAC (5.27) on the two-link arm, without and with training"
figures: ["Fig. 5.3", "Fig. 5.4", "Fig. 5.5", "Fig. 5.6"]
plot: phase
kind: robot
scenario: tracking.yaml
conditions:
  - {what: sampling rate, value: "1 kHz", source: chosen,
     why: "Chapter 5 states no rate; the stability map of robot_mrac (docs/results/stability-maps.md) shows the rates at which task 1 stays bounded"}
  - {what: law integration, value: "current-sample Euler: Theta_k = (1 - sigma_k h) Theta_(k-1) - h/alpha P*^T e_k omega_k^T", source: assumed,
     why: "the thesis gives the law in continuous time only"}
  - {what: task length, value: "10 s (five periods of q_d)", source: chosen,
     why: "the thesis does not give it; whole periods so that a trained task starts where the last ended"}
  - {what: judging window, value: "whole run", source: assumed, why: "Figs. 5.3-5.6 plot whole tasks"}
  - {what: plant, value: "Bullet btMultiBody (semi-implicit Euler), one step per control period, over DDS in lockstep", source: chosen,
     why: "the project's distributed plant"}
  - {what: torque limit, value: "none (1e7 N m)", source: assumed, why: "the thesis states none"}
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
  - text: "training reduces the tracking error further (max |e| of task 3 below task 2)"
    check: less
    runs: ["task 3 (trained on task 2)"]
    than: "task 2 (trained on task 1)"
    metric: max_abs_error
    expected: holds
  - text: "training significantly reduces the control torque (peak |tau| of task 2 below task 1)"
    check: less
    runs: ["task 2 (trained on task 1)"]
    than: "task 1 (without training)"
    metric: max_abs_torque
    expected: holds
  # Not derived: the thesis gives no number for 5.3. 0.25 rad (1/8 of the 2 rad motion) is our reading of
  # "bounded"; a diverging law leaves it by orders of magnitude.
  - text: "the tracking error stays bounded (below 0.25 rad, our reading: 1/8 of the 2 rad motion) in every task"
    check: bound
    value: 0.25
    expected: holds
