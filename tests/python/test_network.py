"""Network: constructors, accessors as numpy arrays, mechanics, file and
VTK output, topology operations."""
import copy
import math

import numpy as np
import pytest

import vertex

from test_errors import TISSUE_CELLS, TISSUE_XY


def hex_side(K=1.0, A0=1.0, Lam=0.12, Gam=0.04):
    """Independent 1-D minimisation of W per regular hexagon of side a (as
    tests/test_network.c): W(a) = K/2 (A - A0)^2 + 3 Lam a + 18 Gam a^2."""
    a = 0.45
    c = 1.5 * math.sqrt(3.0)
    for _ in range(50):
        A = c * a * a
        d1 = K * (A - A0) * 2 * c * a + 3 * Lam + 36 * Gam * a
        d2 = K * (2 * c * a) ** 2 + K * (A - A0) * 2 * c + 36 * Gam
        a -= d1 / d2
    W = 0.5 * K * (c * a * a - A0) ** 2 + 3 * Lam * a + 18 * Gam * a * a
    return a, c * a * a, W


def test_hexagonal_ground_state():
    with vertex.Network.hexagonal(6, 8) as net:
        assert (net.cell_count, net.vertex_count, net.bond_count) == (48, 96, 144)
        a, A, W = hex_side()
        # 1e-9: the library brackets and bisects, this Newton iteration runs to round-off
        assert abs(net.energy() / net.cell_count - W) < 1e-9
        assert np.allclose(net.cell_areas, A, atol=1e-9)
        assert np.allclose(net.cell_perimeters, 6 * a, atol=1e-9)
        assert np.allclose(net.cell_shape_indices, 6 * a / math.sqrt(A), atol=1e-9)
        assert np.all(net.cell_sides == 6)
        assert np.allclose(net.cell_elongations, 0, atol=1e-12)
        box = net.box
        assert isinstance(box, vertex.Box)
        assert math.isclose(box.lx, 6 * math.sqrt(3) * a, rel_tol=1e-12)
        assert math.isclose(box.ly, 8 * 1.5 * a, rel_tol=1e-12) and box.skew == 0
        assert np.allclose(net.box_matrix, [[box.lx, 0], [0, box.ly]])
        assert net.max_force() < 1e-12
        assert np.abs(net.gradient()).max() < 1e-12
        assert np.allclose(net.forces(), -net.gradient())
        assert np.allclose(net.stress(), 0, atol=1e-9)
        sh = net.shear_stress()
        assert isinstance(sh, vertex.Nematic) and abs(sh.norm) < 1e-9
        m = net.mechanics
        assert (m.K, m.A0, m.Gamma, m.Lambda0, m.Sigma_a, m.psi) == (
            1.0, 1.0, 0.04, 0.12, 0.0, 0.0)
        net.check()


def test_mechanics_keywords():
    d = vertex.Mechanics.defaults()
    assert d == {"K": 1.0, "A0": 1.0, "Gamma": 0.04, "Lambda0": 0.12, "Sigma_a": 0.0,
                 "psi": 0.0}
    assert "Lambda0=0.12" in vertex.Mechanics.__doc__
    with vertex.Network.hexagonal(4, 4, Lambda0=0.2, Gamma=0.05) as net:
        a, _A, W = hex_side(Lam=0.2, Gam=0.05)
        assert abs(net.energy() / net.cell_count - W) < 1e-9
        assert np.allclose(net.tensions, 0.2)
        assert net.mechanics.Lambda0 == 0.2
    m = vertex.Mechanics(K=2.0)
    m.psi = 0.5
    assert m.as_dict()["psi"] == 0.5 and m == m.copy() and "K=2.0" in repr(m)
    with pytest.raises(AttributeError):
        m.nonsense = 1
    with pytest.raises(AttributeError):
        m.nonsense


def test_positions_and_tensions(hexnet):
    xy = hexnet.positions
    assert xy.shape == (hexnet.vertex_count, 2) and xy.dtype == np.float64
    xy[0, 0] = 99  # a copy: the network does not change
    assert hexnet.positions[0, 0] != 99
    moved = hexnet.positions
    v = int(np.argmin(np.abs(moved - np.array(hexnet.box[:2]) / 2).sum(axis=1)))  # inside
    moved[v] += (0.01, -0.02)
    hexnet.positions = moved
    assert np.allclose(hexnet.positions[v], moved[v])
    assert hexnet.max_force() > 1e-4
    t = hexnet.tensions
    assert t.shape == (hexnet.bond_count,) and np.all(t == 0.12)
    t[::5] *= 1.1
    hexnet.tensions = t
    assert np.array_equal(hexnet.tensions, t)
    hexnet.set_tension(1, 0.3)
    assert hexnet.tension(1) == 0.3
    with pytest.raises(ValueError):
        hexnet.tensions = np.ones(3)
    with pytest.raises(ValueError):
        hexnet.tensions = np.full(hexnet.bond_count, np.inf)


def test_cell_mechanics(hexnet):
    assert hexnet.cell_mechanics(2) == (1.0, 1.0, 0.04)
    hexnet.set_cell_mechanics(2, A0=1.5)
    assert hexnet.cell_mechanics(2) == (1.0, 1.5, 0.04)
    hexnet.set_cell_mechanics(2, K=2.0, Gamma=0.1)
    assert hexnet.cell_mechanics(2) == (2.0, 1.5, 0.1)
    with pytest.raises(vertex.InvalidArgumentError):
        hexnet.set_cell_mechanics(2, A0=-1)
    with pytest.raises(vertex.InvalidArgumentError):
        hexnet.cell_mechanics(10 ** 5)


def test_deform_and_stress(hexnet):
    lx, ly, _s = hexnet.box
    hexnet.deform([[1.05, 0.0], [0.0, 1 / 1.05]])
    assert math.isclose(hexnet.box.lx, 1.05 * lx) and math.isclose(hexnet.box.ly, ly / 1.05)
    with vertex.Solver() as s:
        s.relax(hexnet)
    sigma = hexnet.stress()
    assert sigma.shape == (2, 2) and sigma[0, 0] > sigma[1, 1]
    sh = hexnet.shear_stress()
    assert math.isclose(sh.xx, 0.5 * (sigma[0, 0] - sigma[1, 1]), rel_tol=1e-12)
    assert sh.matrix().shape == (2, 2) and -math.pi / 2 <= sh.angle <= math.pi / 2
    with pytest.raises(vertex.InvalidArgumentError):
        hexnet.deform([[1, 0], [0, -1]])
    with pytest.raises(ValueError):
        hexnet.deform([1, 2, 3])


def test_ids_polygons_bonds(hexnet):
    assert np.array_equal(hexnet.cell_ids, np.arange(hexnet.cell_count))
    assert np.array_equal(np.sort(hexnet.vertex_ids), np.arange(hexnet.vertex_count))
    assert np.all(hexnet.vertex_degrees == 3)
    verts, xy = hexnet.cell_polygon(0)
    assert verts.shape == (6,) and xy.shape == (6, 2)
    # shoelace area of the unwrapped polygon is the cell area
    x, y = xy[:, 0], xy[:, 1]
    area = 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)
    assert math.isclose(area, hexnet.cell_areas[0], rel_tol=1e-12)
    polys = hexnet.polygons()
    assert len(polys) == hexnet.cell_count and all(p.shape == (6, 2) for p in polys)
    centroids = hexnet.cell_centroids
    assert centroids.shape == (hexnet.cell_count, 2)
    assert np.allclose(centroids[0], xy.mean(axis=0))
    b = hexnet.bond(0)
    assert isinstance(b, vertex.Bond) and b.m != b.n
    ends, shifts, lengths = hexnet.bonds()
    assert ends.shape == shifts.shape == (hexnet.bond_count, 2)
    assert np.allclose(lengths, lengths[0]) and lengths[0] == b.length
    with pytest.raises(IndexError):
        hexnet.bond(hexnet.bond_count)
    with pytest.raises(IndexError):
        hexnet.cell_polygon(-1)
    ms = hexnet.mean_shape()
    assert isinstance(ms, vertex.MeanShape)
    assert math.isclose(ms.area, hexnet.cell_areas.mean(), rel_tol=1e-12)
    assert math.isclose(ms.shape_index, hexnet.cell_shape_indices.mean(), rel_tol=1e-12)


def test_clone_read_write(tmp_path, noisy):
    twin = noisy.clone()
    assert np.array_equal(twin.positions, noisy.positions)
    for other in (copy.copy(noisy), copy.deepcopy(noisy)):
        assert np.array_equal(other.tensions, noisy.tensions)
        other.close()
    twin.set_tension(0, 1.0)
    assert noisy.tension(0) != 1.0
    twin.close()
    path = tmp_path / "net.vxn"
    noisy.write(path)
    with vertex.Network.read(str(path)) as back:
        # hex doubles: exact
        assert np.array_equal(back.positions, noisy.positions)
        assert np.array_equal(back.tensions, noisy.tensions)
        assert back.energy() == noisy.energy()
    with vertex.Network.from_bytes(path.read_bytes()) as back:
        assert np.array_equal(back.positions, noisy.positions)
    with vertex.Network.from_bytes(path.read_text()) as back:
        assert back.cell_count == noisy.cell_count


def test_from_polygons():
    with vertex.Network.from_polygons(TISSUE_XY, TISSUE_CELLS, (2.0, 3.0)) as net:
        assert (net.cell_count, net.vertex_count, net.bond_count) == (4, 8, 12)
        assert math.isclose(net.cell_areas.sum(), 6.0, rel_tol=1e-12)
        with vertex.Solver() as s:
            stats = s.relax(net)
        assert stats.max_force < 1e-8
    # the same cells with options: per-edge tensions, per-cell A0, explicit tolerance
    n_edges = sum(len(c) for c in TISSUE_CELLS)
    with vertex.Network.from_polygons(TISSUE_XY, TISSUE_CELLS, (2.0, 3.0, 0.0),
                                      tension=np.full(n_edges, 0.2),
                                      cell_A0=[1.0, 1.2, 1.4, 1.6], merge_tolerance=1e-9,
                                      Gamma=0.05) as net:
        assert np.allclose(net.tensions, 0.2)
        assert net.cell_mechanics(3) == (1.0, 1.6, 0.05)
    # explicit image shifts: the minimum-image ones, written out
    with vertex.Network.from_polygons(TISSUE_XY, TISSUE_CELLS, [[2, 0], [0, 3]]) as ref:
        shifts = []
        for cell in TISSUE_CELLS:
            for k, m in enumerate(cell):
                n = cell[(k + 1) % len(cell)]
                d = np.subtract(TISSUE_XY[n], TISSUE_XY[m]) / (2.0, 3.0)
                shifts.append(tuple(-np.round(d).astype(int)))
        with vertex.Network.from_polygons(TISSUE_XY, TISSUE_CELLS, (2.0, 3.0),
                                          edge_shift=shifts) as net:
            assert np.array_equal(net.positions, ref.positions)
    with pytest.raises(ValueError):
        vertex.Network.from_polygons(TISSUE_XY, TISSUE_CELLS, (2.0, 3.0), edge_shift=[(0, 0)])
    with pytest.raises(ValueError):
        vertex.Network.from_polygons([1, 2, 3], TISSUE_CELLS, (2.0, 3.0))
    with pytest.raises(ValueError):
        vertex.Network.from_polygons(TISSUE_XY, TISSUE_CELLS, (2.0, 3.0), cell_K=[1.0])


def test_voronoi():
    a = vertex.Network.voronoi(30, aspect=1.5, seed=7, lloyd_steps=20)
    b = vertex.Network.voronoi(30, aspect=1.5, seed=7, lloyd_steps=20)
    assert a.cell_count == 30
    assert np.array_equal(a.positions, b.positions)  # same seed: bitwise
    assert math.isclose(a.box.lx / a.box.ly, 1.5, rel_tol=1e-12)
    assert math.isclose(a.box.lx * a.box.ly, 30.0, rel_tol=1e-12)
    with vertex.Solver() as s:
        s.relax(a)
    assert a.max_force() < 1e-8
    a.close()
    b.close()
    with pytest.raises(vertex.InvalidArgumentError):
        vertex.Network.voronoi(2)


def test_constructor_is_not_public():
    with pytest.raises(TypeError, match="hexagonal"):
        vertex.Network()


def test_topology_operations(hexnet):
    n0 = hexnet.cell_count
    hexnet.t1(0, turn=1, length=0.05, time=1.5)
    assert hexnet.event_count == 1
    ev = hexnet.events()[0]
    assert ev.type == vertex.EventType.T1 and ev.time == 1.5
    assert ev.event_class == vertex.EventClass.T1 and "t1" in repr(ev)
    assert len(ev.ring) == 4 and -1 not in ev.cells_after
    assert math.isclose(hexnet.bond(0).length, 0.05, rel_tol=1e-12)
    hexnet.t1(0, turn=-1, length=0.05)
    hexnet.set_bond_length(0, 0.3)
    assert math.isclose(hexnet.bond(0).length, 0.3, rel_tol=1e-12)
    hexnet.divide(5, angle=0.3, time=2.0)
    assert hexnet.cell_count == n0 + 1
    assert hexnet.event(hexnet.event_count - 1).type == vertex.EventType.DIVISION
    assert hexnet.tension(hexnet.bond_count - 1) == hexnet.mechanics.Lambda0
    hexnet.divide(6, angle=1.0, tension=0.2)
    assert hexnet.tension(hexnet.bond_count - 1) == 0.2
    v = hexnet.extrude(7, time=3.0)
    assert hexnet.vertex_degrees[v] >= 4
    assert hexnet.cell_count == n0 + 1
    hexnet.clear_events()
    assert hexnet.event_count == 0 and hexnet.events() == []
    # the high-order vertex is resolved by topology passes and relaxations
    counts, changed = hexnet.apply_topology(rng=np.random.default_rng(1), time=3.0)
    assert changed and counts.splits >= 1 and isinstance(counts, vertex.EventCounts)
    with vertex.Solver() as s:
        for _ in range(10):
            s.relax(hexnet)
            counts, changed = hexnet.apply_topology(rng=np.random.default_rng(1))
            if not changed:
                break
    assert np.all(hexnet.vertex_degrees == 3)
    hexnet.check()
    with pytest.raises(vertex.InvalidArgumentError):
        hexnet.t1(0, turn=2)
    with pytest.raises(vertex.InvalidArgumentError):
        hexnet.event(10 ** 6)


def test_topology_pass_reports_classes(hexnet):
    hexnet.extrude(3)
    hexnet.extrude(20)
    seen = []

    def on_class(net, cls, events):
        assert net is hexnet
        seen.append((cls, [e.type for e in events]))

    opts = vertex.TopologyOptions(a_min=0.0, constant_cell_number=True)
    counts, changed = hexnet.topology_pass(opts, rng=np.random.default_rng(5), on_class=on_class)
    assert changed and seen and seen[0][0] == vertex.EventClass.T1
    assert all(t in (vertex.EventType.SPLIT, vertex.EventType.T1) for t in seen[0][1])
    assert counts.splits == len(seen[0][1])
    # an exception in the report stops the pass and is raised here
    hexnet.extrude(10)

    def bad(net, cls, events):
        raise KeyError("stop here")

    with pytest.raises(KeyError, match="stop here"):
        hexnet.topology_pass({"a_min": 0.0}, rng=np.random.default_rng(5), on_class=bad)
    hexnet.topology_pass(rng=np.random.default_rng(5))
    hexnet.check()


def test_random_sources(hexnet):
    import random
    hexnet.ou_step(0.06, 0.01, rng=np.random.default_rng(2))
    t1 = hexnet.tensions
    assert np.std(t1) > 0
    hexnet.ou_step(0.06, 0.01, rng=random.Random(2))
    hexnet.ou_step(0.06, 0.01, lambda0=0.12, tau=2.0, rng=vertex.RandomSource(lambda: 0.25))
    # delta_lambda = 0: no random number needed
    hexnet.ou_step(0.0, 0.01)
    # an exception in the generator is raised again, tensions unchanged
    t2 = hexnet.tensions

    def broken():
        raise ZeroDivisionError("rng")

    with pytest.raises(ZeroDivisionError):
        hexnet.ou_step(0.06, 0.01, rng=vertex.RandomSource(broken, broken))
    assert np.array_equal(hexnet.tensions, t2)
    with pytest.raises(vertex.InvalidArgumentError):
        hexnet.ou_step(0.06, 0.01)  # noise needs a source
    with pytest.raises(TypeError):
        vertex.RandomSource.of(42)
    src = vertex.RandomSource.of(np.random.default_rng(0), library_gaussian=True)
    assert src.gaussian is None
    assert vertex.RandomSource.of(src) is src


def test_repr_and_names(hexnet):
    assert "36 cells" in repr(hexnet)
    assert vertex.event_type_name(vertex.EventType.EXTRUSION) == "extrusion"
    assert vertex.event_type_name(99) == "unknown"
    assert vertex.event_type_class(vertex.EventType.DIVISION) == vertex.EventClass.DIVISION
    assert vertex.BoxMode.of("Pure_Shear") == vertex.BoxMode.PURE_SHEAR
    with pytest.raises(ValueError, match="fixed, pure_shear, simple_shear"):
        vertex.BoxMode.of("shear")
    c = vertex.EventCounts(t1=2) + vertex.EventCounts(t1=1, merges=4)
    assert c.t1 == 3 and c.merges == 4 and c.as_dict()["splits"] == 0 and "t1=3" in repr(c)
