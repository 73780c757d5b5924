"""Triangulation analyser: triangles as arrays, the shear decomposition,
feeding by hand, by a protocol and by frames."""
import math

import numpy as np
import pytest

import vertex


def test_triangles_as_arrays(hexnet):
    lx, ly, _s = hexnet.box
    with vertex.Analyser(hexnet, "dual") as dual, \
            vertex.Analyser(hexnet, vertex.Triangulation.SUBCELLULAR) as sub:
        assert dual.kind == vertex.Triangulation.DUAL and "dual" in repr(dual)
        assert sub.kind == vertex.Triangulation.SUBCELLULAR
        assert dual.triangle_count == hexnet.vertex_count
        assert sub.triangle_count == 6 * hexnet.cell_count
        for an in (dual, sub):
            tri = an.triangles()
            n = an.triangle_count
            assert tri["corners"].shape == (n, 3, 2) and tri["q"].shape == (n, 2)
            assert tri["area"].shape == tri["theta"].shape == tri["owner"].shape == (n,)
            assert tri["corner_id"].shape == (n, 3)
            # both triangulations tile the box (1e-12 relative: a sum of ~200 areas)
            assert math.isclose(tri["area"].sum(), lx * ly, rel_tol=1e-12)
            one = an.triangle(3)
            assert np.array_equal(one["corners"], tri["corners"][3])
            assert one["area"] == tri["area"][3] and tuple(one["q"]) == tuple(tri["q"][3])
            q = an.mean_elongation(hexnet)
            assert isinstance(q, vertex.Nematic) and q.norm < 1e-12
        # the dual triangles of a regular lattice are equilateral
        assert np.allclose(dual.triangles()["q"], 0, atol=1e-12)
        assert np.all(sub.triangles()["corner_id"][:, 0] == -1)
        with pytest.raises(vertex.InvalidArgumentError):
            dual.triangle(10 ** 6)
    with pytest.raises(ValueError):
        vertex.Analyser(hexnet, "hexagonal")


def test_triangle_shape():
    # the equilateral triangle of unit area with a side along +x
    s = math.sqrt(4 / math.sqrt(3))
    area, q, theta = vertex.triangle_shape([(0, 0), (s, 0), (s / 2, s * math.sqrt(3) / 2)])
    assert math.isclose(area, 1.0, rel_tol=1e-12) and q.norm < 1e-12
    assert math.isclose(theta, -5 * math.pi / 6, rel_tol=1e-12)
    area, q, _t = vertex.triangle_shape([0, 0, 2, 0, 0, 1])
    assert area == 1.0 and q.xx > 0  # stretched along x
    with pytest.raises(ValueError):
        vertex.triangle_shape([0, 0, 1, 1])


def test_decomposition_by_hand(hexnet):
    eps = 0.01
    with vertex.Analyser(hexnet, "dual", gauss_points=2, substeps=4) as an, \
            vertex.Solver() as solver:
        hexnet.deform([[math.exp(eps), 0], [0, math.exp(-eps)]])
        solver.relax(hexnet)
        an.advance(hexnet, 1.0)
        d = an.cumulative()
        assert isinstance(d, vertex.ShearDecomposition) and d.time == 1.0
        # the whole box: V~ = symtl(dh/dt h^-1) integrated, eps along xx
        assert math.isclose(d.total.xx, eps, rel_tol=1e-9) and abs(d.total.xy) < 1e-12
        # closure: total = elongation + t1 + division + extrusion + correlation + residual
        s = sum(np.asarray(getattr(d, t)) for t in
                ("elongation", "t1", "division", "extrusion", "correlation", "residual"))
        assert np.allclose(s, np.asarray(d.total), atol=1e-15)
        arr = d.as_array()
        assert arr.shape == (len(d.TERMS), 2) and np.array_equal(arr[0], d.total)
        assert "total" in d.as_dict() and "ShearDecomposition" in repr(d)
        hexnet.t1(5, length=0.05)
        an.rearrange(hexnet, "t1")
        d2 = an.cumulative()
        assert np.asarray(d2.t1).any() and d2.total == d.total
        st = an.statistics()
        assert isinstance(st, vertex.AnalyserStats)
        assert st.continuous_updates == 1 and st.t1_updates == 1
        assert st.triangles == an.triangle_count and "t1_updates=1" in repr(st)
        assert st.as_dict()["rollbacks"] == 0
        with pytest.raises(vertex.TopologyError):
            an.advance(vertex.Network.hexagonal(4, 4), 2.0)


def test_attached_to_a_protocol():
    rate, t = 0.1, 0.5
    with vertex.Network.hexagonal(6, 6) as net:
        with vertex.Protocol(net, seed=2, box=("pure_shear", rate)) as p, \
                vertex.Analyser(net, "dual") as an:
            p.attach(an)
            p.advance(t)
            d = an.cumulative()
            assert math.isclose(d.total.xx, rate * t, rel_tol=1e-6)
            assert math.isclose(d.time, t)
            assert an.statistics().continuous_updates >= 50
        # closing the analyser closed the protocol it fed (no detach in the C API)
        assert p.closed


def test_closing_an_attached_analyser_closes_the_protocol(hexnet):
    p = vertex.Protocol(hexnet, seed=1)
    an = vertex.Analyser(hexnet, "subcellular")
    p.attach(an)
    p.step()
    an.close()
    assert p.closed and an.closed
    with pytest.raises(ValueError, match="closed Protocol"):
        p.step()


def test_frames(hexnet):
    frames = []
    with vertex.Protocol(hexnet, seed=6, box=("simple_shear", 0.2)) as p:
        frames.append((p.time, hexnet.clone()))
        for _ in range(4):
            p.advance(0.1)
            frames.append((p.time, hexnet.clone()))
    with vertex.Analyser(frames[0][1], "dual", frame_substeps=20) as an:
        for k, (t, net) in enumerate(frames[1:]):
            if k % 2:
                an.feed_frame(net, t)
            else:
                an.feed_frame(net, t, lineage=np.empty((0, 2), dtype=int))
        d = an.cumulative()
        assert d.total.xy > 0 and math.isclose(d.time, frames[-1][0])
    for _t, net in frames:
        net.close()
