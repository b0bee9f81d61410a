"""ntvarm: adaptive control of robot manipulators, from Python.

    import ntvarm
    arm = ntvarm.Model("thesis2link")
    tau = ntvarm.rnea(arm, q, qd, qdd)                 # numpy arrays in, numpy arrays out
    rec = ntvarm.Recording("runs/default-.../recording.mcap")
    states = rec.to_numpy("ntvarm/joint_state")        # {"log_time_ns": ..., "q": (n, dof), ...}
    run = ntvarm.launch("scenarios/default.yaml", set={"duration": 5})
    law = ntvarm.controller("performance_adaptive", arm, k=[30, 30])   # the core's registry
    tau = law.compute(t, q, qd, q_d, qd_d, qdd_d)
    ntvarm.describe("performance_adaptive")            # declared parameters, defaults, units, docs

The dynamics are the C++ core's (equation numbers of the thesis in each docstring); recordings are read by
the project's own MCAP reader and decoded with the IDL types; launch() runs `ntv launch`.
"""
from ._ntvarm import (  # noqa: F401
    Controller,
    FilteredRegressor,
    Model,
    controller,
    controller_types,
    coriolis,
    coriolis_tensor,
    describe,
    forward_dynamics,
    gravity,
    inertia_matrix,
    regressor,
    rnea,
    robot_names,
)
from .recording import Recording  # noqa: F401
from .run import Run, launch  # noqa: F401
