"""The corotational beam kernel, tested directly: tangent vs finite differences, symmetry, rigid motion."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fem.elements import corotational_beam as beam


def _setup(m=6, seed=0):
    rng = np.random.default_rng(seed)
    x_e = rng.normal(size=(m, 2, 2))
    dx0, l0 = beam.initial_geometry(x_e)
    ea = rng.uniform(50, 200, m)
    ei = rng.uniform(0.5, 2, m)
    return rng, dx0, l0, ea, ei


def _forces(dx0, l0, ea, ei, d, tangent=False):
    """Internal force of elements displaced by d (m, 6) from the undeformed state."""
    # (C-ordered increments, as the solvers pass: one compiled specialisation)
    dth = np.ascontiguousarray(d[:, [2, 5]])
    es = beam.update_state(*beam.initial_state(dx0), d[:, 3:5] - d[:, 0:2], dth)
    if tangent:
        return beam.internal_force_and_tangent(l0, ea, ei, *es)
    return beam.internal_force(l0, ea, ei, *es)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_tangent_matches_central_difference(seed):
    rng, dx0, l0, ea, ei = _setup(seed=seed)
    d = rng.normal(size=(len(l0), 6)) * 0.3
    f, k, _ = _forces(dx0, l0, ea, ei, d, tangent=True)
    h = 1e-6
    k_fd = np.zeros_like(k)
    for j in range(6):
        dp, dm = d.copy(), d.copy()
        dp[:, j] += h
        dm[:, j] -= h
        k_fd[:, :, j] = (_forces(dx0, l0, ea, ei, dp)[0] - _forces(dx0, l0, ea, ei, dm)[0]) / (2 * h)
    scale = np.abs(k).max(axis=(1, 2))[:, None, None]
    assert np.abs(k - k_fd).max() / scale.min() < 1e-6


def test_tangent_is_symmetric():
    rng, dx0, l0, ea, ei = _setup()
    d = rng.normal(size=(len(l0), 6))
    _, k, _ = _forces(dx0, l0, ea, ei, d, tangent=True)
    assert np.allclose(k, k.transpose(0, 2, 1), rtol=0, atol=1e-12 * np.abs(k).max())


@settings(max_examples=60, deadline=None)
@given(angle=st.floats(-20.0, 20.0), tx=st.floats(-5, 5), ty=st.floats(-5, 5))
def test_zero_force_under_rigid_motion(angle, tx, ty):
    """Translation plus a rotation of any size (several turns included) strains nothing."""
    _, dx0, l0, ea, ei = _setup()
    es = beam.initial_state(dx0)
    x_nodes = np.zeros((len(l0), 2, 2))
    x_nodes[:, 1] = dx0
    # apply the rotation in increments of < pi, as a solver path would, so psi unwinds to `angle`
    n_inc = int(np.ceil(abs(angle) / 3.0)) + 1
    c_prev = dx0
    dth = np.full((len(l0), 2), angle / n_inc)
    for k in range(1, n_inc + 1):
        a = angle * k / n_inc
        rot = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
        chord = dx0 @ rot.T
        es = beam.update_state(*es, chord - c_prev, dth)
        c_prev = chord
    f, q = beam.internal_force(l0, ea, ei, *es)
    assert np.allclose(es[2], angle, atol=1e-12)
    assert np.abs(q).max() < 1e-9 * ea.max()
    assert np.abs(f).max() < 1e-9 * ea.max()
    # translation alone: both ends move by (tx, ty), the chord does not change
    es_t = beam.update_state(*beam.initial_state(dx0), np.zeros_like(dx0) * (tx + ty), 0 * dth)
    assert np.abs(beam.internal_force(l0, ea, ei, *es_t)[0]).max() == 0.0


def test_linear_limit_matches_euler_bernoulli_stiffness():
    """At the undeformed state the tangent is the textbook 6x6 frame element stiffness."""
    dx0 = np.array([[2.0, 0.0]])
    l0 = np.array([2.0])
    ea, ei = np.array([10.0]), np.array([3.0])
    _, k, _ = _forces(dx0, l0, ea, ei, np.zeros((1, 6)), tangent=True)
    L, EA, EI = 2.0, 10.0, 3.0
    ref = np.array([
        [EA / L, 0, 0, -EA / L, 0, 0],
        [0, 12 * EI / L**3, 6 * EI / L**2, 0, -12 * EI / L**3, 6 * EI / L**2],
        [0, 6 * EI / L**2, 4 * EI / L, 0, -6 * EI / L**2, 2 * EI / L],
        [-EA / L, 0, 0, EA / L, 0, 0],
        [0, -12 * EI / L**3, -6 * EI / L**2, 0, 12 * EI / L**3, -6 * EI / L**2],
        [0, 6 * EI / L**2, 2 * EI / L, 0, -6 * EI / L**2, 4 * EI / L],
    ])
    assert np.allclose(k[0], ref, rtol=1e-12, atol=1e-12)
