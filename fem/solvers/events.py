"""Events: conditions on converged states that stop a solve or are recorded (like ``solve_ivp``'s events).

An event is a callable ``g(state) -> float``; it *occurs* at a converged state where ``g(state) <= 0``. Its
attribute ``terminal`` (default ``True``, set it as ``g.terminal = False``) says whether the solve stops
there. Other attributes of ``solve_ivp``'s events (``direction``, a count for ``terminal``) are not read.

Two events are built in and *compiled*: load control (:func:`~fem.solvers.load_control.solve_load_control`,
and so displacement control) evaluates them inside its compiled loop, so that a solve whose events are all
compiled (and has no callback) is still one compiled call:

* :class:`Instability`: the tangent stiffness is not positive definite (a limit or bifurcation point
  passed);
* :class:`LineCrossing`: one of a set of points carried by nodes (each offset along the frame's normal at its
  node, e.g. an edge of a beam of finite thickness) reaches a straight line (contact with a symmetry plane
  or a wall).

They are ordinary event callables too (``g(state)`` in numpy): any solver takes them, and a solve with
other events evaluates them in the given order as before. Their occurrences are the same either way.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from ..errors import ModelError
from .compiled_events import EVENT_LINE, EVENT_UNSTABLE, NO_EVENTS, CompiledEvents
from .result import State

__all__ = ["EventFunction", "EventMonitor", "Instability", "LineCrossing"]

#: ``g(state) -> float``; the event occurs where the value is <= 0
EventFunction = Callable[[State], float]



def _check_terminal(terminal) -> bool:
    if not isinstance(terminal, bool):
        raise ModelError("events", f"terminal must be True or False, got {terminal!r}")
    return terminal


class Instability:
    """Event: the tangent stiffness at a converged state is not positive definite (``state.stable`` is
    False: Cholesky failed, so an equilibrium past a limit or bifurcation point).

    ``g(state)`` is +1 for a stable state and -1 otherwise. Compiled in load control (read off the
    factorisation of the converged tangent).

    Parameters
    ----------
    terminal : bool
        Stop the solve where it occurs (default).
    name : str
        The event's ``__name__`` (in the result and its message).
    """

    kind = EVENT_UNSTABLE

    def __init__(self, *, terminal: bool = True, name: str = "instability"):
        self.terminal = _check_terminal(terminal)
        self.__name__ = str(name)

    def __call__(self, state: State) -> float:
        return 1.0 if state.stable else -1.0

    def __repr__(self) -> str:
        return f"Instability(terminal={self.terminal}, name={self.__name__!r})"


class LineCrossing:
    """Event: a point carried by one of the given nodes reaches the line through ``point`` with normal
    ``normal`` (the side the normal points to is the free side).

    Point ``i`` is node ``nodes[i]`` moved by ``offsets[i]`` along the unit normal of the frame at that node:
    the normal ``(-t_y, t_x)`` (to the left) of the direction ``t`` that halves the angle between the
    current chords of the elements ``elements[i] = (a, b)`` (each chord from the element's first node to its
    second; the same element twice for the end of a chain). An offset of half the section thickness thus
    follows an edge of the beam, through any rotation.

    ``g(state)`` is the least signed distance of the points from the line [m] (<= 0: a point is on the line
    or beyond). Compiled in load control, where the exact distances are only computed once the cheap
    bound ``normal . (x_node - point) - |offset|`` reaches 0 (only the sign is needed there).

    Parameters
    ----------
    point : array_like, shape (2,)
        A point of the line [m].
    normal : array_like, shape (2,)
        Normal of the line, pointing to the free side (any length > 0).
    nodes : array_like of int, shape (k,)
        The nodes carrying the points (k >= 1).
    offsets : array_like, shape (k,), optional
        Offsets along the frame's normal at each node [m] (default 0: the nodes themselves).
    elements : array_like of int, shape (k, 2), optional
        The two elements whose chords give the frame's direction at each node; needed where an offset is
        not 0.
    terminal : bool
        Stop the solve where it occurs (default).
    name : str
        The event's ``__name__``.
    """

    kind = EVENT_LINE

    def __init__(self, point, normal, nodes, offsets=None, elements=None, *, terminal: bool = True,
                 name: str = "line_crossing"):
        p = np.array(point, dtype=float).reshape(-1)
        nrm = np.array(normal, dtype=float).reshape(-1)
        if p.shape != (2,) or not (math.isfinite(p[0]) and math.isfinite(p[1])):
            raise ModelError("events", f"LineCrossing point: expected 2 finite coordinates, got {point!r}")
        length = math.hypot(nrm[0], nrm[1]) if nrm.shape == (2,) else 0.0
        if not 0 < length < math.inf:
            raise ModelError("events", f"LineCrossing normal: expected a finite non-zero 2-vector, got "
                             f"{normal!r}")
        idx = np.array(nodes)
        if idx.ndim != 1 or idx.size == 0 or idx.dtype.kind not in "iu":
            raise ModelError("events", "LineCrossing nodes: expected a non-empty sequence of node indices")
        k = idx.size
        off = np.zeros(k) if offsets is None else np.array(offsets, dtype=float).reshape(-1)
        if off.shape != (k,) or not np.isfinite(off).all():
            raise ModelError("events", f"LineCrossing offsets: expected {k} finite values [m]")
        if elements is None:
            if off.any():
                raise ModelError("events", "LineCrossing: offsets need the elements giving the direction at "
                                 "each node")
            el = np.zeros((k, 2), dtype=np.int64)
        else:
            el = np.array(elements)
            if el.shape != (k, 2) or el.dtype.kind not in "iu":
                raise ModelError("events", f"LineCrossing elements: expected ({k}, 2) element indices")
        self.point = p
        self.normal = nrm / length
        self.nodes = idx.astype(np.int64, copy=False)
        self.offsets = off
        self.elements = el.astype(np.int64, copy=False)
        for a in (self.point, self.normal, self.nodes, self.offsets, self.elements):
            a.flags.writeable = False
        self.terminal = _check_terminal(terminal)
        self.__name__ = str(name)

    def check(self, n_nodes: int, n_elements: int) -> None:
        """Raise :class:`~fem.errors.ModelError` when a node or element index is not in the model."""
        if self.nodes.min() < 0 or self.nodes.max() >= n_nodes:
            raise ModelError("events", f"LineCrossing nodes: indices must lie in [0, {n_nodes - 1}]")
        if self.elements.min() < 0 or self.elements.max() >= n_elements:
            raise ModelError("events", f"LineCrossing elements: indices must lie in [0, {n_elements - 1}]")

    def distances(self, state: State, nodes_xy: np.ndarray | None = None) -> np.ndarray:
        """Signed distance of each point from the line at ``state`` [m], shape (k,).

        ``nodes_xy`` (n, 2): the model's node coordinates, which the state does not carry; they are taken
        from the first solve that used this event when not given."""
        xy = self._xy if nodes_xy is None else np.asarray(nodes_xy, dtype=float)[self.nodes]
        if xy is None:
            raise ModelError("events", "LineCrossing: node coordinates unknown (pass nodes_xy)")
        pos = xy + state.u[self.nodes, :2]
        ca, cb = state.chord[self.elements[:, 0]], state.chord[self.elements[:, 1]]
        t = ca / np.hypot(ca[:, 0], ca[:, 1])[:, None] + cb / np.hypot(cb[:, 0], cb[:, 1])[:, None]
        t /= np.hypot(t[:, 0], t[:, 1])[:, None]
        pos[:, 0] -= self.offsets * t[:, 1]
        pos[:, 1] += self.offsets * t[:, 0]
        return (pos - self.point) @ self.normal

    _xy = None

    def bind(self, nodes_xy: np.ndarray) -> None:
        """Remember the model's node coordinates (what ``g(state)`` needs besides the state)."""
        self._xy = np.asarray(nodes_xy, dtype=float)[self.nodes]

    def __call__(self, state: State) -> float:
        return float(self.distances(state).min())

    def __repr__(self) -> str:
        return f"LineCrossing({self.nodes.size} nodes, terminal={self.terminal}, name={self.__name__!r})"


#: the compiled events' arrays when there are none (the types the compiled loop expects)
class EventMonitor:
    """Evaluates events at converged states and remembers where each occurred.

    Parameters
    ----------
    events : callable or sequence of callables or None
        Event functions ``g(state) -> float``, each with an optional boolean attribute ``terminal``;
        :class:`Instability` and :class:`LineCrossing` are compiled where the solver can.
    model : Model, optional
        The model solved (a :class:`LineCrossing` needs its node coordinates; its indices are checked).

    Attributes
    ----------
    names : tuple of str
        Each event's ``__name__``.
    terminal : tuple of bool
    compiled_index : tuple of int
        For each event, its index among the compiled ones (-1: a Python callable).
    """

    def __init__(self, events: EventFunction | Sequence[EventFunction] | None, model=None):
        if events is None:
            events = ()
        elif callable(events):
            events = (events,)
        elif isinstance(events, (str, bytes)) or not isinstance(events, Sequence):
            raise ModelError("events", f"expected a callable g(state) -> float or a sequence of them, got "
                             f"{events!r}")
        self._functions = tuple(events)
        for i, g in enumerate(self._functions):
            if not callable(g):
                raise ModelError("events", f"events[{i}] must be a callable g(state) -> float, got {g!r}")
            terminal = getattr(g, "terminal", True)
            if not isinstance(terminal, bool):
                raise ModelError("events", f"events[{i}].terminal must be True or False, got {terminal!r}")
        self.terminal = tuple(getattr(g, "terminal", True) for g in self._functions)
        self.names = tuple(getattr(g, "__name__", type(g).__name__) for g in self._functions)
        self._hits = tuple([] for _ in self._functions)
        index, c = [], 0
        for g in self._functions:
            if isinstance(g, (Instability, LineCrossing)):
                index.append(c)
                c += 1
            else:
                index.append(-1)
        self.compiled_index = tuple(index)
        self._nodes_xy = None
        if model is not None:
            self._nodes_xy = np.asarray(model.nodes, dtype=float)
            for g in self._functions:
                if isinstance(g, LineCrossing):
                    g.check(model.n_nodes, model.n_elements)
                    g.bind(self._nodes_xy)

    @property
    def has_python(self) -> bool:
        """Whether some event is a plain callable (evaluated in Python at every level)."""
        return -1 in self.compiled_index

    def compiled(self) -> CompiledEvents:
        """The compiled events' arrays for load control's compiled loop (the monitor made with the
        model)."""
        events = [g for g, c in zip(self._functions, self.compiled_index, strict=True) if c >= 0]
        if not events:
            return NO_EVENTS
        nodes_xy = self._nodes_xy
        kind = np.array([g.kind for g in events], dtype=np.int64)
        terminal = np.array([g.terminal for g in events], dtype=np.int64)
        lines = [g for g in events if isinstance(g, LineCrossing)]
        ptr = np.zeros(len(events) + 1, dtype=np.int64)
        line = np.zeros((len(events), 4))
        for e, g in enumerate(events):
            size = 0
            if isinstance(g, LineCrossing):
                size = g.nodes.size
                line[e, :2], line[e, 2:] = g.point, g.normal
            ptr[e + 1] = ptr[e] + size
        if len(lines) == 1:  # copies: the line's arrays are read-only, which numba types apart from the
            g = lines[0]     # writable ones of the other cases (one more compilation of load control's loop)
            return CompiledEvents(kind, terminal, ptr, g.nodes.copy(), g.elements.copy(), g.offsets.copy(),
                                  g._xy, line)
        if lines:
            nodes = np.concatenate([g.nodes for g in lines])
            elements = np.concatenate([g.elements for g in lines])
            offsets = np.concatenate([g.offsets for g in lines])
        else:
            nodes, elements, offsets = NO_EVENTS.nodes, NO_EVENTS.elements, NO_EVENTS.offsets
        return CompiledEvents(kind, terminal, ptr, nodes, elements, offsets, nodes_xy[nodes], line)

    def check(self, state: State, compiled_hits=None) -> int | None:
        """Evaluate every event at ``state``; the index of the first terminal event that occurred, or None.

        ``compiled_hits``: whether each compiled event occurred there (as the compiled loop found); without
        it every event is evaluated in Python.

        Raises
        ------
        ModelError
            When an event does not return a real number (NaN included).
        """
        fired = None
        for i, g in enumerate(self._functions):
            c = self.compiled_index[i]
            if compiled_hits is not None and c >= 0:
                occurred = bool(compiled_hits[c])
            else:
                raw = g.distances(state, self._nodes_xy).min() if isinstance(g, LineCrossing) else g(state)
                try:
                    value = float(raw)
                except (TypeError, ValueError):
                    value = math.nan
                if math.isnan(value):
                    raise ModelError("events", f"events[{i}] ({self.names[i]}) returned {raw!r} at load "
                                     f"factor {state.load_factor:.6g}: expected a real number")
                occurred = value <= 0.0
            if occurred:
                self._hits[i].append(state)
                if fired is None and self.terminal[i]:
                    fired = i
        return fired

    def result_fields(self, fired: int | None, state: State | None) -> dict:
        """The event fields of a :class:`SolveResult` (``fired``: index returned by :meth:`check`)."""
        return {"event_index": fired, "event_name": None if fired is None else self.names[fired],
                "event_state": None if fired is None else state,
                "event_states": tuple(tuple(h) for h in self._hits)}

    def message(self, fired: int, state: State) -> str:
        """Words for a terminal event."""
        return f"event {fired} ({self.names[fired]}) fired at load factor {state.load_factor:.6g}"
