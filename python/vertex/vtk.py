"""VTK output (vertex/vtk.h): Network.write_vtk() writes one .vtp file; a
VtkSeries writes frames PREFIX_kkkkkk.vtp and the collection PREFIX.pvd,
by hand or as a protocol observer (Protocol.add_observer(series): the
library's own observer, no Python per step)."""
from ctypes import byref, c_void_p

from . import _ffi
from ._base import Options, Resource, document
from ._ffi import check, cstr, lib
from .enums import VtkField

__all__ = ["VtkSeriesOptions", "VtkSeries"]


class VtkSeriesOptions(Options):
    _struct = _ffi.VxVtkSeriesOptions
    _init = "vx_vtk_series_options_init"
    _fields = {
        "interval": "as an observer: a frame every this many steps, >= 1",
        "fields": "fields of every frame (VtkField mask)",
        "write_start": "as an observer: also a frame at Phase.START",
    }
    _bools = frozenset({"write_start"})

    def __getattr__(self, name):
        v = super().__getattr__(name)
        return VtkField(v) if name == "fields" else v


document(VtkSeriesOptions, """Options of a VtkSeries (vx_vtk_series_options).""")


class VtkSeries(Resource):
    """A VTK time series: ``VtkSeries("out/run", interval=5)``; write(net,
    time) adds a frame [time in tau_Lambda]. The directory must exist.
    Closing the series removes it from the protocols it observes."""

    _kind = "VtkSeries"

    def __init__(self, prefix, options=None, **fields):
        opts = VtkSeriesOptions.coerce(options).copy().update(**fields)
        out = c_void_p()
        check(lib.vx_vtk_series_create(byref(out), cstr(prefix), byref(opts._c)))
        self._adopt(out.value, lib.vx_vtk_series_destroy)

    def write(self, network, time):
        """Write one frame of ``network`` at ``time`` and update the .pvd."""
        check(lib.vx_vtk_series_write(self._ptr, network._ptr, float(time)))

    @property
    def frame_count(self):
        """Number of frames written so far."""
        return lib.vx_vtk_series_frame_count(self._ptr)

    def __repr__(self):
        if self.closed:
            return "<vertex.VtkSeries (closed)>"
        return "<vertex.VtkSeries %d frames>" % self.frame_count
