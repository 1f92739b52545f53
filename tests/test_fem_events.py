"""Stop conditions as events (like ``scipy.integrate.solve_ivp``'s), and the result's status."""

import numpy as np
import pytest
from fem_helpers import cantilever

from fem.errors import ModelError
from fem.model import Model
from fem.solvers import (
    STATUS_COMPLETED,
    STATUS_EVENT,
    SolveResult,
    Tolerances,
    solve_arc_length,
    solve_displacement_control,
    solve_load_control,
)

LEVELS = np.arange(1.0, 11.0)  # 1, 2, ..., 10


def _beyond(level):
    """An event that occurs once the load factor exceeds ``level``."""
    def beyond(state):
        return level - state.load_factor
    return beyond


def _von_mises(a=1.0, H=0.2, EA=1e4):
    nodes = np.array([[-a, 0.0], [0.0, H], [a, 0.0]])
    sup = np.zeros((3, 3), bool)
    sup[0, :2] = sup[2, :2] = True
    loads = np.zeros((3, 3))
    loads[1, 1] = -1.0
    return Model(nodes, [[0, 1], [1, 2]], EA, 1e-10 * EA * a**2, sup, loads)


def test_a_completed_solve_says_so():
    r = solve_load_control(cantilever(8), LEVELS)
    assert r.status == STATUS_COMPLETED
    assert r.message == f"converged at 10 load levels in {r.increments} increments"
    assert r.event_index is None and r.event_name is None and r.event_state is None
    assert r.event_states == ()


def test_terminal_event_stops_at_the_first_level_where_it_occurs():
    m = cantilever(16)
    full = solve_load_control(m, LEVELS, condense_dofs=[3 * 16 + 1])
    seen = []
    r = solve_load_control(m, LEVELS, condense_dofs=[3 * 16 + 1], events=[_beyond(5.5)], callback=seen.append)
    assert r.status == STATUS_EVENT
    assert r.event_index == 0 and r.event_name == "beyond"
    assert r.event_state is r.states[-1] and r.event_state.load_factor == 6.0
    assert "event 0 (beyond) fired at load factor 6" in r.message and "level 6 of 10" in r.message
    # the states reached up to there, exactly those of the uninterrupted solve
    assert len(r.states) == 6 and np.array_equal(r.load_factors, LEVELS[:6])
    assert r.iterations.shape == (6,) and len(r.residual_history) == 6 and r.condensed.shape == (6, 1, 1)
    for a, b in zip(r.states, full.states[:6], strict=True):
        assert np.array_equal(a.u, b.u) and np.array_equal(a.q, b.q)
    assert np.array_equal(r.condensed, full.condensed[:6])
    assert seen == list(r.states)  # the callback sees every state kept, the event's included
    assert r.event_states == ((r.states[-1],),)


def test_non_terminal_event_is_recorded_and_the_solve_goes_on():
    beyond = _beyond(5.5)
    beyond.terminal = False
    r = solve_load_control(cantilever(8), LEVELS, events=beyond)
    assert r.status == STATUS_COMPLETED and r.event_index is None and len(r.states) == 10
    assert [s.load_factor for s in r.event_states[0]] == [6.0, 7.0, 8.0, 9.0, 10.0]
    assert np.array_equal(r.event_load_factors[0], LEVELS[5:])
    assert all(a is b for a, b in zip(r.event_states[0], r.states[5:], strict=True))


def test_first_terminal_event_in_order_wins_and_all_are_evaluated():
    quiet = _beyond(2.5)
    quiet.terminal = False
    r = solve_load_control(cantilever(8), LEVELS, events=[quiet, _beyond(3.5), _beyond(3.2)])
    assert r.status == STATUS_EVENT and r.event_index == 1 and r.load_factors[-1] == 4.0
    assert [len(h) for h in r.event_states] == [2, 1, 1]  # quiet at 3 and 4; both terminal ones at 4


def test_an_event_stops_before_a_level_that_cannot_be_reached():
    """Without the event this solve raises ConvergenceError at the second level."""
    tol = Tolerances(max_iter=3, max_cuts=1)
    r = solve_load_control(cantilever(16), [0.01, 10.0], tolerances=tol, events=_beyond(0.005))
    assert r.status == STATUS_EVENT and len(r.states) == 1


def test_events_in_displacement_control_and_arc_length():
    ws = np.linspace(0.02, 0.38, 19)
    r = solve_displacement_control(_von_mises(), 1, "v", -ws, events=lambda s: -s.reactions[1, 1] - 10.0)
    assert r.status == STATUS_EVENT  # the apex force falls below 10 N past the limit point (~29.5 N)
    P = [-s.reactions[1, 1] for s in r.states]
    assert len(P) == 9 and P[-1] <= 10.0 < min(P[:-1]) and max(P) > 29.0

    def unstable(state):
        return 1.0 if state.stable else -1.0

    r = solve_arc_length(_von_mises(), 0.01, max_steps=500, events=unstable)
    assert r.status == STATUS_EVENT and r.event_name == "unstable"
    assert not r.states[-1].stable and all(s.stable for s in r.states[:-1])
    assert "stopped at step" in r.message
    r = solve_arc_length(_von_mises(), 0.01, max_steps=5)
    assert r.status == STATUS_COMPLETED and r.message == "arc length: 5 steps"


@pytest.mark.parametrize("events", [3.0, "g", [lambda s: 1.0, None]])
def test_events_must_be_callables(events):
    with pytest.raises(ModelError) as info:
        solve_load_control(cantilever(4), [1.0], events=events)
    assert info.value.field == "events"


def test_terminal_must_be_a_bool_and_values_real():
    g = _beyond(1.0)
    g.terminal = 2  # solve_ivp's count of occurrences is not supported
    with pytest.raises(ModelError, match=r"events\[0\]\.terminal must be True or False"):
        solve_load_control(cantilever(4), [1.0], events=g)
    with pytest.raises(ModelError, match=r"events\[0\] \(<lambda>\) returned nan at load factor 1"):
        solve_load_control(cantilever(4), [1.0], events=lambda s: float("nan"))


def test_result_status_is_validated():
    with pytest.raises(ValueError, match="status"):
        SolveResult("converged", "", (), np.array([]), np.array([]), (), 0, 0)
    with pytest.raises(ValueError, match="event_index"):
        SolveResult(STATUS_EVENT, "", (), np.array([]), np.array([]), (), 0, 0)
