"""Assembly and the corotational update, against references written here (dense scatter, exact rotation)."""

import numpy as np
from fem_helpers import cantilever

from fem.assembly import Assembler
from fem.elements import corotational_beam as beam
from fem.model import Model


def _ring(n=12):
    """A closed polygonal ring (RCM must keep its band narrow), pinned enough to have no mechanism."""
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    nodes = np.c_[np.cos(a), np.sin(a)]
    el = np.c_[np.arange(n), (np.arange(n) + 1) % n]
    sup = np.zeros((n, 3), bool)
    sup[0, :2] = True
    sup[n // 2, 1] = True
    rng = np.random.default_rng(3)
    return Model(nodes, el, rng.uniform(1e3, 2e3, n), rng.uniform(1, 2, n), sup)


def test_banded_tangent_equals_dense_scatter():
    m = _ring()
    asm = Assembler.from_model(m)
    rng = np.random.default_rng(0)
    u = np.zeros(m.n_dofs)
    u[asm.free] = rng.normal(size=asm.n_eq) * 0.05
    es = asm.advance(asm.initial_state(), u)
    F, band, _ = asm.evaluate(es)
    # reference: dense global matrix from the element matrices, restricted to the free DOFs
    _, k_e, _ = beam.internal_force_and_tangent(asm.l0, m.EA, m.EI, *es)
    K = np.zeros((m.n_dofs, m.n_dofs))
    for e in range(m.n_elements):
        K[np.ix_(asm.elem_dofs[e], asm.elem_dofs[e])] += k_e[e]
    perm = np.argsort(asm.eq[asm.free])
    Kf = K[np.ix_(asm.free, asm.free)][np.ix_(perm, perm)]
    dense_from_band = np.zeros((asm.n_eq, asm.n_eq))
    bw = asm.bandwidth
    for d in range(bw + 1):
        idx = np.arange(d, asm.n_eq)
        dense_from_band[idx - d, idx] = band[bw - d, d:]
        dense_from_band[idx, idx - d] = band[bw - d, d:]
    assert np.allclose(dense_from_band, Kf, rtol=1e-12, atol=1e-9 * np.abs(Kf).max())
    assert bw <= 8  # RCM: a ring of 12 nodes has a half-bandwidth of a few nodes' DOFs, not 3 n


def test_corotational_increment_turns_chords_exactly():
    """A linearised rigid rotation of a cantilever about its clamp becomes an exact rotation."""
    m = cantilever(10, L=1.0)
    m = m.replace(supports=np.r_[[[True, True, False]], np.zeros((10, 3), bool)])
    asm = Assembler.from_model(m)
    omega = 0.6
    x = m.nodes
    d = np.zeros(m.n_dofs)
    d[0::3], d[1::3], d[2::3] = -omega * x[:, 1], omega * x[:, 0], omega  # linearised rotation
    out = asm.corotational_increment(asm.initial_state(), d)
    R = np.array([[np.cos(omega), -np.sin(omega)], [np.sin(omega), np.cos(omega)]])
    exact = x @ R.T - x
    assert np.allclose(out[0::3], exact[:, 0], atol=1e-12)
    assert np.allclose(out[1::3], exact[:, 1], atol=1e-12)
    es = asm.advance(asm.initial_state(), out)
    _, _, q = asm.evaluate(es)
    ea = m.EA.max()
    assert np.abs(q[:, 0]).max() < 1e-14 * ea and np.abs(q[:, 1:]).max() < 1e-9  # no stretch, no bending
    # the plain linearised increment stretches every element by about omega^2 / 2
    es_lin = asm.advance(asm.initial_state(), d)
    _, _, q_lin = asm.evaluate(es_lin)
    assert np.allclose(q_lin[:, 0], ea * (np.sqrt(1 + omega**2) - 1), rtol=1e-9)


def test_rcm_is_scipys():
    """The numbering's reverse Cuthill-McKee (pure Python, no scipy.sparse import) gives scipy's order on
    connected graphs whose lowest degree is one node's (scipy breaks ties between seeds by an unstable
    argsort, ours by node number), and a permutation of every graph's nodes (several components,
    multi-edges, isolated nodes)."""
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import reverse_cuthill_mckee

    from fem.numbering import rcm

    rng = np.random.default_rng(11)
    for trial in range(200):
        n = int(rng.integers(4, 80))
        # a ring of n - 1 nodes, chords across it, and one pendant node: connected, one node of lowest degree
        ring = np.c_[np.arange(n - 1), (np.arange(n - 1) + 1) % (n - 1)]
        extra = rng.integers(0, n - 1, size=(int(rng.integers(0, n)), 2))
        conn = np.r_[ring, extra[extra[:, 0] != extra[:, 1]], [[int(rng.integers(0, n - 1)), n - 1]]]
        perm = rng.permutation(n)  # node numbers in any order
        conn = perm[conn].astype(np.int64)
        if trial % 2:  # and the rest: components, isolated nodes (a permutation of the nodes)
            conn = conn[rng.random(len(conn)) < 0.6]
        order = rcm(n, conn)
        assert np.array_equal(np.sort(order), np.arange(n))
        if trial % 2 == 0:
            rows, cols = np.r_[conn[:, 0], conn[:, 1]], np.r_[conn[:, 1], conn[:, 0]]
            g = csr_matrix((np.ones(rows.size), (rows, cols)), shape=(n, n))
            assert np.array_equal(order, reverse_cuthill_mckee(g, symmetric_mode=True)), (n, conn.tolist())


def test_models_of_one_topology_share_the_numbering_not_the_values():
    """Two models with the same elements and supports reuse one numbering; their lengths, stiffnesses and
    chord-fit factors are their own."""
    a = _ring()
    b = Model(a.nodes * 2.0, a.elements, a.EA * 3.0, a.EI, a.supports)
    asm_a, asm_b = Assembler.from_model(a), Assembler.from_model(b)
    assert np.array_equal(asm_a.eq, asm_b.eq) and asm_a.bandwidth == asm_b.bandwidth
    assert asm_a.eq is asm_b.eq  # computed once for the topology, not again
    assert np.allclose(asm_b.l0, 2.0 * asm_a.l0)
    assert not np.allclose(asm_a.arrays[8], asm_b.arrays[8])  # the chord fit's factors (weights EA / l0)
    # the kernels' tables are the assembler's own writable copies
    assert asm_a.arrays[0].flags.writeable and asm_a.arrays[0] is not asm_b.arrays[0]
