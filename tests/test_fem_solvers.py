"""The nonlinear solvers against references our code did not produce: linear closed forms, the exact elastica
(Mattiasson 1981, and elliptic integrals computed here), the rolled-up cantilever and the von Mises truss."""

import numpy as np
import pytest
from fem_helpers import cantilever
from scipy.optimize import brentq, minimize_scalar
from scipy.special import ellipe, ellipeinc, ellipk, ellipkinc

from fem.errors import ConvergenceError, ModelError
from fem.model import Model
from fem.solvers import Tolerances, solve_arc_length, solve_displacement_control, solve_load_control

# Mattiasson (1981), Int. J. Numer. Meth. Eng. 17, table: cantilever under a fixed-direction tip load
MATTIASSON = {1.0: (0.30172, 0.05643), 2.0: (0.49346, 0.16064), 5.0: (0.71379, 0.38763),
              10.0: (0.81061, 0.55500)}


def elastica_tip(alpha):
    """Exact tip deflections (w/L, u/L) of the inextensible cantilever for alpha = P L^2 / EI.

    With k^2 = (1 + sin theta_L)/2 and sin phi0 = 1/(sqrt(2) k):  sqrt(alpha) = K(k) - F(phi0, k),
    u/L = 1 - sqrt(2 sin theta_L / alpha),  w/L = 1 - 2 (E(k) - E(phi0, k)) / sqrt(alpha)
    (Bisshopp & Drucker 1945).
    """
    def f(th):
        m = (1 + np.sin(th)) / 2
        return ellipk(m) - ellipkinc(np.arcsin(1 / np.sqrt(2 * m)), m) - np.sqrt(alpha)

    th = brentq(f, 1e-12, np.pi / 2 - 1e-12, xtol=1e-15)
    m = (1 + np.sin(th)) / 2
    phi0 = np.arcsin(1 / np.sqrt(2 * m))
    return 1 - 2 * (ellipe(m) - ellipeinc(phi0, m)) / np.sqrt(alpha), 1 - np.sqrt(2 * np.sin(th) / alpha), th


def test_elliptic_reference_reproduces_mattiasson_table():
    for alpha, (w, u) in MATTIASSON.items():
        we, ue, _ = elastica_tip(alpha)
        assert abs(we - w) < 1e-5 and abs(ue - u) < 1e-5


def test_linear_cantilever_and_bar():
    L, EI, EA, P = 2.0, 3.0, 5e6, 1e-6
    r = solve_load_control(cantilever(8, L, EI, EA, tip=(0, P, 0)), [1.0], condense_dofs=[3 * 8 + 1])
    assert r.states[0].u[-1, 1] == pytest.approx(P * L**3 / (3 * EI), rel=1e-6)
    assert r.condensed[0, 0, 0] == pytest.approx(3 * EI / L**3, rel=1e-6)
    r = solve_load_control(cantilever(8, L, EI, EA, tip=(P * 1e6, 0, 0)), [1.0])
    assert r.states[0].u[-1, 0] == pytest.approx(P * 1e6 * L / EA, rel=1e-9)


@pytest.mark.parametrize("angle", [0.0, 0.7, -2.5])
def test_mattiasson_cantilever_and_rotated_model(angle):
    """Error <= 2e-4 at 32 elements; a model rotated as a whole gives the same response."""
    c, s = np.cos(angle), np.sin(angle)
    m = cantilever(32, angle=angle, tip=(-s, c, 0.0))  # load normal to the beam's initial axis
    r = solve_load_control(m, list(MATTIASSON))
    for st, alpha in zip(r.states, MATTIASSON, strict=True):
        ux, uy = st.u[-1, 0], st.u[-1, 1]
        along, across = c * ux + s * uy, -s * ux + c * uy
        we, ue, th = elastica_tip(alpha)
        assert abs(across - we) < 2e-4 and abs(-along - ue) < 2e-4, alpha
        assert st.u[-1, 2] == pytest.approx(th, abs=5e-4)


def test_mesh_convergence_slope_is_two():
    alpha = 5.0
    we, _, _ = elastica_tip(alpha)
    ns = np.array([4, 8, 16, 32])
    err = []
    for n in ns:
        r = solve_load_control(cantilever(int(n), EA=1e9), [alpha])
        err.append(abs(r.states[0].u[-1, 1] - we))
    slope = -np.polyfit(np.log(ns), np.log(err), 1)[0]
    assert 1.8 < slope < 2.3, (err, slope)


def test_cantilever_rolls_into_a_full_circle():
    n, L, EI = 64, 1.0, 1.0
    m = cantilever(n, L, EI, tip=(0, 0, 2 * np.pi * EI / L))
    r = solve_load_control(m, [0.25, 0.5, 0.75, 1.0])
    tip = r.states[-1].u[-1]
    assert np.hypot(L + tip[0], tip[1]) < 1e-3 * L  # back at the clamp
    assert tip[2] == pytest.approx(2 * np.pi, rel=1e-9)  # not wrapped to 0
    # twice round: rotations carry on past 2 pi
    r2 = solve_load_control(m, [1.0, 2.0], max_increment=0.25)
    assert r2.states[-1].u[-1, 2] == pytest.approx(4 * np.pi, rel=1e-9)
    assert r2.states[-1].psi.max() > 3 * np.pi


def _von_mises(a=1.0, H=0.2, EA=1e4):
    nodes = np.array([[-a, 0.0], [0.0, H], [a, 0.0]])
    sup = np.zeros((3, 3), bool)
    sup[0, :2] = sup[2, :2] = True  # pinned
    loads = np.zeros((3, 3))
    loads[1, 1] = -1.0
    return Model(nodes, [[0, 1], [1, 2]], EA, 1e-10 * EA * a**2, sup, loads)


def _von_mises_closed_form(w, a=1.0, H=0.2, EA=1e4):
    """Apex load P (downward) at apex deflection w for bars with N = EA (l - L0) / L0."""
    L0, ln = np.hypot(a, H), np.hypot(a, H - w)
    return 2 * EA * (L0 - ln) / L0 * (H - w) / ln


def test_arc_length_traces_von_mises_snap_through():
    H = 0.2
    r = solve_arc_length(_von_mises(H=H), 0.01, max_steps=500, events=lambda s: 2.2 * H + s.u[1, 1])
    w = np.array([-s.u[1, 1] for s in r.states])
    lam = r.load_factors
    P = _von_mises_closed_form(w)
    assert np.abs(lam - P).max() < 1e-4 * P.max()
    rising = w < H  # the first limit point lies on the branch before the apex passes the supports
    w_limit = w[rising][np.argmax(lam[rising])]
    assert w.max() > 2.2 * H > w_limit  # followed past the limit point and the snap
    assert lam.min() < -0.5 * lam[rising].max()  # through the negative-load branch
    assert any(not s.stable for s in r.states) and r.states[0].stable


def test_unconverged_solve_raises_with_last_converged_load():
    """Too few iterations allowed: the error says how far the path got and carries that state."""
    m = cantilever(16)
    with pytest.raises(ConvergenceError) as info:
        solve_load_control(m, [0.01, 10.0], tolerances=Tolerances(max_iter=3, max_cuts=1))
    err = info.value
    assert err.last_converged_load == pytest.approx(0.01)
    assert err.last_state is not None and err.last_state.load_factor == pytest.approx(0.01)
    assert "last converged load level: 0.01" in str(err)


def test_load_control_jumps_to_the_remote_branch_past_a_limit_point():
    """Beyond the von Mises limit load, load control can only find the snapped-through equilibrium."""
    p_max = -minimize_scalar(lambda w: -_von_mises_closed_form(w), bounds=(0, 0.2), method="bounded",
                             options={"xatol": 1e-12}).fun
    r = solve_load_control(_von_mises(), [0.5 * p_max, 1.2 * p_max])
    w = -r.states[-1].u[1, 1]
    assert w > 0.4 and r.states[-1].load_factor == pytest.approx(_von_mises_closed_form(w), rel=1e-6)


def test_displacement_control_passes_the_limit_point():
    H = 0.2
    ws = np.linspace(0.02, 0.38, 19)
    r = solve_displacement_control(_von_mises(H=H), 1, "v", -ws)
    P = np.array([-s.reactions[1, 1] for s in r.states])
    assert np.allclose(P, _von_mises_closed_form(ws), rtol=0, atol=1e-4 * P.max())


def test_residual_floor_does_not_grow_with_mesh():
    """Converges to a tight tolerance on fine meshes (round-off in N stays at increment size)."""
    for n in (64, 1024):
        r = solve_load_control(cantilever(n, EA=1e7), np.arange(1.0, 11.0), tolerances=Tolerances(rtol=1e-11))
        assert r.status == "completed" and r.iterations.max() <= 15


@pytest.mark.parametrize("field,kwargs", [
    ("nodes", {"nodes": [[0, 0], [np.nan, 0]]}),
    ("elements", {"elements": [[0, 0]]}),
    ("elements", {"nodes": [[0, 0], [0, 0]]}),
    ("EI", {"EI": -1.0}),
    ("EA", {"EA": 0.0}),
    ("supports", {"supports": np.zeros((2, 3), bool)}),
])
def test_bad_model_input_names_the_field(field, kwargs):
    base = dict(nodes=[[0, 0], [1, 0]], elements=[[0, 1]], EA=1.0, EI=1.0,
                supports=[[True, True, True], [False, False, False]])
    base.update(kwargs)
    with pytest.raises(ModelError) as info:
        Model(**base)
    assert info.value.field == field


def test_mechanism_is_reported_as_unsupported():
    sup = np.zeros((2, 3), bool)
    sup[0, 0] = True  # only one translation held: free to rotate and slide
    m = Model([[0, 0], [1, 0]], [[0, 1]], 1.0, 1.0, sup, [[0, 0, 0], [0, 1, 0]])
    with pytest.raises(ModelError) as info:
        solve_load_control(m, [1.0])
    assert info.value.field == "supports"
