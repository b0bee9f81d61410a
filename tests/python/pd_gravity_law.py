"""The PD + gravity law (4.1) written in Python for controller type `python`: the same arithmetic, in the same
order, as core/src/control/pd_gravity.cpp (tau = -kv*qd - kp*(q - q_d) + G(q), elementwise), so that a
lockstep run gives the C++ law's plant.csv bit for bit."""
import numpy as np

import ntvarm


class PdGravityLaw:
    def __init__(self, robot, dof, kv=40.0, kp=400.0, fail_after=None):
        self.model = ntvarm.Model(robot)
        self.kv = np.broadcast_to(np.asarray(kv, dtype=float), (dof,)).copy()
        self.kp = np.broadcast_to(np.asarray(kp, dtype=float), (dof,)).copy()
        # For the fallback test: raise in the (fail_after+1)-th update.
        self.fail_after = fail_after
        self.updates = 0

    def update(self, t, dt, q, qd, q_d, qd_d, qdd_d):
        if self.fail_after is not None and self.updates >= self.fail_after:
            raise RuntimeError("the law broke down on purpose")
        self.updates += 1
        return -(self.kv * qd) - self.kp * (q - q_d) + ntvarm.gravity(self.model, q)
