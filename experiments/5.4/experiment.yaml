# Section 5.4: LTV plant of relative degree 1, (s^2 - 6s + 2 sin 4t) y = [s(2 + sin 4t) + 1] u, model
# (s + 10) y_m = 100 sin t, law (5.39)/(5.49)/(5.51) with the thesis's gains. In process (not a robot).
id: "5.4"
title: "LTV plant of relative degree 1, with and without theta_g"
figures: ["Fig. 5.7", "Fig. 5.8", "Fig. 5.9", "Fig. 5.10"]
plot: mrac_siso
kind: mrac_5_4
conditions:
  - {what: sampling rate, value: "none: the law runs in continuous time with the plant (RK4, 1 ms steps)", source: chosen,
     why: "Chapter 5 states no sampling rate; halving the step changes e by < 1e-6 (tests/mrac)"}
  - {what: law integration, value: "integrated with the plant by RK4 (no sample-and-hold)", source: chosen,
     why: "the law is a differential equation and Chapter 5 simulates it as one"}
  - {what: judging window, value: "t >= 2 s", source: chosen,
     why: "Figs. 5.7-5.8 name no window; the start-up transient reaches 2.9 (with theta_g) before 2 s; the whole-run figure is printed beside"}
runs:
  - {label: "with theta_g", with_theta_g: true}
  - {label: "without theta_g", with_theta_g: false}
claims:
  - text: "with theta_g: |e| <= 0.25 (about 2.5 % of the model output) after the transient"
    check: bound
    runs: ["with theta_g"]
    value: 0.25
    expected: holds
  - text: "with theta_g: |e| <= 0.25 over the whole run"
    check: bound
    runs: ["with theta_g"]
    value: 0.25
    window: whole_run
    conditions:
      - {what: judging window, value: "whole run", source: chosen, why: "the claim without our window"}
    expected: fails  # the start-up transient reaches 2.9 before 2 s
    band: [2.5, 3.3]
  - text: "without theta_g the error is unacceptable: at least twice the error with theta_g"
    check: worse
    runs: ["without theta_g"]
    than: "with theta_g"
    factor: 2
    expected: fails  # measured ratio 1.20 (0.104 against 0.086): worse, not unacceptable
    band: [1.15, 1.25]  # a change of the law towards the thesis (ratio >= 2) or away from it leaves the band
