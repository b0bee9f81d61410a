# Section 5.4: LTV plant of relative degree 1, (s^2 - 6s + 2 sin 4t) y = [s(2 + sin 4t) + 1] u, model
# (s + 10) y_m = 100 sin t, law (5.39)/(5.49)/(5.51) with the thesis's gains. In process (not a robot).
id: "5.4"
title: "LTV plant of relative degree 1, with and without theta_g"
figures: ["Fig. 5.7", "Fig. 5.8", "Fig. 5.9", "Fig. 5.10"]
plot: mrac_siso
kind: mrac_5_4
runs:
  - {label: "with theta_g", with_theta_g: true}
  - {label: "without theta_g", with_theta_g: false}
claims:
  - text: "with theta_g: |e| <= 0.25 (about 2.5 % of the model output) after the transient"
    check: bound
    runs: ["with theta_g"]
    value: 0.25
    expected: holds
  - text: "without theta_g the error is unacceptable: at least twice the error with theta_g"
    check: worse
    runs: ["without theta_g"]
    than: "with theta_g"
    factor: 2
    expected: fails  # measured ratio 1.2 (0.104 against 0.086): worse, not unacceptable
