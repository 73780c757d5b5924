"""VTK output: single files with a choice of fields, series by hand and
as the library's own protocol observer."""
import xml.etree.ElementTree as ET

import pytest

import vertex

from conftest import mark_called


def arrays(path):
    root = ET.parse(path).getroot()
    return {a.get("Name") for a in root.iter("DataArray") if a.get("Name")}


def test_write_vtk(tmp_path, hexnet):
    full = tmp_path / "full.vtp"
    hexnet.write_vtk(full)
    names = arrays(full)
    assert {"area", "perimeter", "shape_index", "elongation", "sides", "cell_id", "tension",
            "length", "vertex_id", "box"} <= names
    only = tmp_path / "area.vtp"
    hexnet.write_vtk(str(only), fields=vertex.VtkField.AREA)
    names = arrays(only)
    assert "area" in names and "perimeter" not in names and "tension" not in names
    hexnet.write_vtk(tmp_path / "mix.vtp", fields=vertex.VtkField.SIDES | vertex.VtkField.BONDS)
    assert {"sides", "tension"} <= arrays(tmp_path / "mix.vtp")
    with pytest.raises(vertex.InputOutputError):
        hexnet.write_vtk(tmp_path / "no" / "such" / "dir.vtp")
    with pytest.raises(ValueError):
        hexnet.write_vtk(tmp_path / "x.vtp", fields=1 << 12)


def test_series_by_hand(tmp_path, hexnet):
    d = vertex.VtkSeriesOptions.defaults()
    assert d == {"interval": 1, "fields": vertex.VtkField.ALL, "write_start": True}
    with vertex.VtkSeries(str(tmp_path / "hand"), fields=vertex.VtkField.AREA) as s:
        s.write(hexnet, 0.0)
        s.write(hexnet, 0.5)
        assert s.frame_count == 2
    pvd = ET.parse(tmp_path / "hand.pvd").getroot()
    assert [ds.get("timestep") for ds in pvd.iter("DataSet")] in (["0", "0.5"],
                                                                  ["0.0", "0.5"])
    with pytest.raises(vertex.InvalidArgumentError):
        vertex.VtkSeries(str(tmp_path / "bad"), interval=0)


def test_series_as_protocol_observer(tmp_path, hexnet):
    series = vertex.VtkSeries(str(tmp_path / "run"), interval=5)
    with vertex.Protocol(hexnet, seed=1) as p:
        oid = p.add_observer(series)
        p.advance(0.2)  # 20 steps: frames at the start and every 5 steps
        assert series.frame_count == 1 + 4
        mark_called("vx_vtk_series_observer")
        p.remove_observer(oid)
        p.advance(0.05)
        assert series.frame_count == 5
        # closing the series removes it from the protocol it observes
        p.add_observer(series)
        series.close()
        p.advance(0.05)
        assert not p.closed
    assert (tmp_path / "run.pvd").exists()
    assert len(list(tmp_path.glob("run_*.vtp"))) == 5
