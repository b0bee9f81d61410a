# The league's base scenario: the Appendix A arm tracking q_d = 1 + sin(2 pi f t) on both joints from rest at
# q = 0, 1 kHz, lockstep over DDS. Each controller and condition is an override. At the thesis's 500 Hz the
# robot MRAC (5.27) and Slotine-Li with their high adaptation gains diverge already on the slow path (the
# same sampling limit as in 6.5: see experiments/6.5.1); at 1 kHz both are stable, so the league runs there.
name: league
robot: thesis2link
dt: 0.001
duration: 6
mode: lockstep
transient: 2.0
seed: 7
plant: {torque_limit: 1e300}  # no limit: what a law asks for is part of the comparison (torque RMS)
controller:
  controllers:
    - {name: c, type: pd_gravity, params: {kp: 400, kv: 40}}
  trajectory: {type: sine, frequency: 0.5, amplitude: 1, offset: 1}
