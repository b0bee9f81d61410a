"""ntvarm.controller() and ntvarm.describe(): the core's controller registry from Python. Oracles: the PD +
gravity law (4.1) written out here with Appendix A's closed-form gravity, and the declarations as the C++
headers state them (pd_gravity.hpp: kv 40 N m s/rad, kp 400 N m/rad)."""
import numpy as np
import pytest

import ntvarm

L1, L2, M1, M2, G = 0.7, 0.5, 10.0, 5.0, 9.8
# Closed form vs recursion: a few ulps of torques of order 100 N m (as in test_dynamics.py).
TOL = 1e-12


def gravity_closed_form(q):
    return np.array([(M1 + M2) * G * L1 * np.cos(q[0]) + M2 * G * L2 * np.cos(q[0] + q[1]),
                     M2 * G * L2 * np.cos(q[0] + q[1])])


@pytest.fixture(scope="module")
def arm():
    return ntvarm.Model("thesis2link")


def test_pd_gravity_computes_4_1(arm):
    law = ntvarm.controller("pd_gravity", arm, kv=[30, 20], kp=300)
    rng = np.random.default_rng(5)
    law.reset(0.0, np.zeros(2), np.zeros(2))
    for k in range(10):
        q, qd, q_d, qd_d, qdd_d = (rng.uniform(-2, 2, 2) for _ in range(5))
        tau = law.compute(0.002 * k, q, qd, q_d, qd_d, qdd_d)
        expected = -np.array([30.0, 20.0]) * qd - 300.0 * (q - q_d) + gravity_closed_form(q)
        assert np.allclose(tau, expected, rtol=0, atol=TOL)
    assert law.type == "pd_gravity"


def test_performance_adaptive_with_k_adapts(arm):
    law = ntvarm.controller("performance_adaptive", arm, k=[30, 30])
    q = np.array([0.3, -0.2])
    law.reset(0.0, q, np.zeros(2))
    before = law.adaptive_state().copy()
    for k in range(50):
        t = 0.002 * k
        tau = law.compute(t, q, np.zeros(2), q + 0.1, np.zeros(2), np.zeros(2))
        assert tau.shape == (2,) and np.all(np.isfinite(tau))
    # A constant tracking error of 0.1 rad drives the adaptive law (6.13): the state moved.
    assert before.size > 0 and not np.array_equal(before, law.adaptive_state())


@pytest.mark.parametrize("kwargs, key", [({"kx": 1}, "kx"), ({"k": [1, 2, 3]}, "k"), ({"k": -1}, "k"),
                                         ({"k": "stiff"}, "k")])
def test_bad_parameters_raise_value_error_naming_the_key(arm, kwargs, key):
    with pytest.raises(ValueError, match=f"'?{key}'?"):
        ntvarm.controller("performance_adaptive", arm, **kwargs)


def test_unknown_type_names_the_known_ones(arm):
    with pytest.raises(ValueError, match="performance_adaptive"):
        ntvarm.controller("no_such_law", arm)


def test_no_model_raises_type_error():
    # A None model must be refused by the binding, not reach the registry as a null model.
    with pytest.raises(TypeError):
        ntvarm.controller("pd_gravity", None)


def test_describe_lists_every_type_with_its_declared_parameters():
    types = [d["type"] for d in ntvarm.describe()]
    assert types == ntvarm.controller_types()
    assert {"pd_gravity", "performance_adaptive", "slotine_li"} <= set(types)
    pd = ntvarm.describe("pd_gravity")
    params = {p["name"]: p for p in pd["params"]}
    assert params["kv"]["default"] == [40.0] and params["kv"]["unit"] == "N m s/rad"
    assert params["kp"]["default"] == [400.0] and params["kp"]["unit"] == "N m/rad"
    assert params["damp_velocity_error"]["kind"] == "flag" and params["damp_velocity_error"]["default"] is False
    assert "K_v" in params["kv"]["doc"]
    assert pd["doc"]
