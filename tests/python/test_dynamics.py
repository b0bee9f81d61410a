"""ntvarm's dynamics from Python against an oracle written here: the closed forms of Appendix A (two point
masses at the link tips, l1 = 0.7 m, l2 = 0.5 m, m1 = 10 kg, m2 = 5 kg, g = 9.8 along -y, q2 relative)."""
import numpy as np
import pytest

import ntvarm

L1, L2, M1, M2, G = 0.7, 0.5, 10.0, 5.0, 9.8
# The closed forms and the recursion agree to rounding: a few ulps of torques of order 100 N m.
TOL = 1e-12


def closed_form(q, qd):
    c2, s2 = np.cos(q[1]), np.sin(q[1])
    m11 = M1 * L1**2 + M2 * (L1**2 + 2 * L1 * L2 * c2 + L2**2)
    m12 = M2 * (L1 * L2 * c2 + L2**2)
    m22 = M2 * L2**2
    h = -M2 * L1 * L2 * s2
    # The Christoffel V (Appendix A's second form, the one with dM/dt - 2V skew).
    v = np.array([[h * qd[1], h * (qd[0] + qd[1])], [-h * qd[0], 0.0]])
    g = np.array([(M1 + M2) * G * L1 * np.cos(q[0]) + M2 * G * L2 * np.cos(q[0] + q[1]),
                  M2 * G * L2 * np.cos(q[0] + q[1])])
    return np.array([[m11, m12], [m12, m22]]), v, g


@pytest.fixture(scope="module")
def arm():
    return ntvarm.Model("thesis2link")


def states(n=20, seed=3):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        yield rng.uniform(-3, 3, 2), rng.uniform(-2, 2, 2), rng.uniform(-5, 5, 2)


def test_model_names_and_sizes(arm):
    assert arm.dof == 2
    assert len(arm.joint_names) == 2
    assert arm.parents == [-1, 0]
    assert arm.parameters.shape == (20,)
    assert "thesis2link" in ntvarm.robot_names()


def test_inertia_coriolis_gravity_match_appendix_a(arm):
    for q, qd, _ in states():
        m, v, g = closed_form(q, qd)
        assert np.allclose(ntvarm.inertia_matrix(arm, q), m, rtol=0, atol=TOL * 100)
        assert np.allclose(ntvarm.coriolis(arm, q, qd), v, rtol=0, atol=TOL * 100)
        assert np.allclose(ntvarm.gravity(arm, q), g, rtol=0, atol=TOL * 1000)


def test_rnea_and_regressor_match_appendix_a(arm):
    for q, qd, qdd in states():
        m, v, g = closed_form(q, qd)
        tau = m @ qdd + v @ qd + g
        scale = max(1.0, np.abs(tau).max())
        assert np.allclose(ntvarm.rnea(arm, q, qd, qdd), tau, rtol=0, atol=TOL * scale * 10)
        y = ntvarm.regressor(arm, q, qd, qdd)
        assert y.shape == (2, 20)
        assert np.allclose(y @ arm.parameters, tau, rtol=0, atol=TOL * scale * 10)
        assert np.allclose(ntvarm.forward_dynamics(arm, q, qd, tau), qdd, rtol=0, atol=1e-9)


def test_coriolis_tensor_reproduces_v(arm):
    for q, qd, qdd in states(5):
        vm = ntvarm.coriolis_tensor(arm, q)
        assert vm.shape == (2, 4)
        assert np.allclose(vm @ np.kron(qd, qdd), ntvarm.coriolis(arm, q, qd) @ qdd, atol=1e-12)


def test_mdot_minus_2v_is_skew_on_a_tree():
    # The 9-joint test arm with a two-finger gripper (a tree). dM/dt by central differences along qd:
    # the O(h^2) error with h = 1e-6 is far below the 1e-6 bound; V itself comes from the library.
    import os
    robot = os.path.join(os.path.dirname(__file__), "..", "..", "robots", "test", "gripper_arm.urdf")
    if not os.path.exists(robot):
        pytest.skip("robots/test/gripper_arm.urdf is not in this tree")
    arm = ntvarm.Model(robot)
    rng = np.random.default_rng(1)
    q, qd = rng.uniform(-1, 1, arm.dof), rng.uniform(-1, 1, arm.dof)
    h = 1e-6
    mdot = (ntvarm.inertia_matrix(arm, q + h * qd) - ntvarm.inertia_matrix(arm, q - h * qd)) / (2 * h)
    s = mdot - 2 * ntvarm.coriolis(arm, q, qd)
    assert np.abs(s + s.T).max() < 1e-6


def filtered_regressor_error(arm, dt, duration=0.5, sigma=10.0):
    """Largest |W zeta - (u - F_*)| over a run of the analytic arm (RK4 over a torque held each period),
    with the true parameters of link 2 as zeta, and the largest |u - F_*|."""
    f = ntvarm.FilteredRegressor(arm, sigma=sigma, dt=dt, unknown_links=[1])
    q, qd = np.zeros(2), np.zeros(2)
    zeta = arm.parameters[10:]
    worst = scale = 0.0
    for k in range(int(round(duration / dt))):
        tau = np.array([50 * np.sin(3 * k * dt), 10 * np.cos(2 * k * dt)]) + ntvarm.gravity(arm, q)
        f.update(q, qd, tau)
        worst = max(worst, np.abs(f.regressor @ zeta - f.target).max())
        scale = max(scale, np.abs(f.target).max())

        def acc(x, v):
            return ntvarm.forward_dynamics(arm, x, v, tau)

        k1q, k1v = qd, acc(q, qd)
        k2q, k2v = qd + dt / 2 * k1v, acc(q + dt / 2 * k1q, qd + dt / 2 * k1v)
        k3q, k3v = qd + dt / 2 * k2v, acc(q + dt / 2 * k2q, qd + dt / 2 * k2v)
        k4q, k4v = qd + dt * k3v, acc(q + dt * k3q, qd + dt * k3v)
        q = q + dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q)
        qd = qd + dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
    return worst, scale


def test_filtered_regressor_explains_the_filtered_torque(arm):
    # With the true parameters W zeta + F_* = u = tau / (D + sigma) (7.33-7.36), up to the first-order-hold
    # discretization of the state filters, an O(dt^2) error: halving dt must divide it by 4 (RK4's own
    # O(dt^4) error is far below), and at 1 kHz it is a small fraction of the filtered torque.
    coarse, scale = filtered_regressor_error(arm, 1e-3)
    fine, _ = filtered_regressor_error(arm, 5e-4)
    assert 3.5 < coarse / fine < 4.5, (coarse, fine)
    assert coarse < 1e-5 * scale, (coarse, scale)


def test_bad_input_raises_value_error(arm):
    with pytest.raises(ValueError):
        ntvarm.rnea(arm, np.zeros(3), np.zeros(2), np.zeros(2))
    with pytest.raises(ValueError):
        ntvarm.Model("no_such_robot")
