"""The ctypes mirrors against the C headers: struct layouts, enumerator
values and constants (printed by tests/python/abi.c, compiled against the
public headers), and the prototypes against the VX_API declarations."""
import ctypes
import glob
import os
import re
import subprocess

import pytest

import vertex
from vertex import _ffi, enums

from conftest import SOURCE_ROOT, c_program


@pytest.fixture(scope="module")
def abi():
    out = subprocess.run([c_program("VX_ABI")], check=True, capture_output=True,
                         text=True).stdout
    structs, fields, enum_values, consts = {}, {}, {}, {}
    for line in out.splitlines():
        kind, name, *rest = line.split()
        if kind == "struct":
            structs[name] = int(rest[0])
        elif kind == "field":
            fields[name] = (int(rest[0]), int(rest[1]))
        elif kind == "enum":
            enum_values[name] = int(rest[0])
        else:
            consts[name] = float.fromhex(rest[0])
    return structs, fields, enum_values, consts


def test_struct_layouts(abi):
    structs, fields, _e, _c = abi
    assert set(structs) == set(_ffi.STRUCTS)
    for cname, S in _ffi.STRUCTS.items():
        assert ctypes.sizeof(S) == structs[cname], cname
        names = [f for f, _t in S._fields_]
        assert {k.split(".", 1)[1] for k in fields if k.split(".")[0] == cname} == set(names)
        for f in names:
            desc = getattr(S, f)
            assert (desc.offset, desc.size) == fields["%s.%s" % (cname, f)], (cname, f)


ENUM_PREFIX = {
    enums.BoxMode: "VX_BOX_", enums.Method: "VX_METHOD_", enums.Ordering: "VX_ORDERING_",
    enums.Fallback: "VX_FALLBACK_", enums.Dynamics: "VX_DYNAMICS_", enums.Phase: "VX_PHASE_",
    enums.EventClass: "VX_EVENT_CLASS_", enums.Triangulation: "VX_TRIANGULATION_",
    enums.Integration: "VX_INTEGRATION_", enums.Rearrangement: "VX_REARRANGEMENT_",
    enums.VtkField: "VX_VTK_", enums.ContinuumKind: "VX_MODEL_", enums.Param: "VX_PARAM_",
}


def test_enums(abi):
    _s, _f, values, consts = abi
    for cls, prefix in ENUM_PREFIX.items():
        c_names = {k[len(prefix):]: v for k, v in values.items() if k.startswith(prefix)
                   and not (prefix == "VX_EVENT_" and k.startswith("VX_EVENT_CLASS_"))}
        assert {n: int(m) for n, m in cls.__members__.items()} == c_names, cls
    events = {k[len("VX_EVENT_"):]: v for k, v in values.items()
              if k.startswith("VX_EVENT_") and not k.startswith("VX_EVENT_CLASS_")}
    assert {m.name: int(m) for m in enums.EventType} == events
    for cls in vertex.errors.STATUS_CLASSES.values():
        assert values[cls.status_name] == cls.status
    assert values["VX_OK"] == 0
    assert {c.status_name for c in vertex.errors.STATUS_CLASSES.values()} == {
        k for k in values if k.startswith("VX_ERR_")}


def test_constants(abi):
    consts = abi[3]
    names = {"K": "K", "A0": "A0", "Gamma": "GAMMA", "Lambda0": "LAMBDA0",
             "DeltaLambda": "DELTA_LAMBDA", "Sigma_a": "SIGMA_A", "dt": "DT", "tau": "TAU"}
    assert vertex.TABLE1 == {k: consts["VX_TABLE1_" + v] for k, v in names.items()}
    assert consts["VX_EVENT_RING_MAX"] == _ffi.EVENT_RING_MAX
    assert consts["VX_CONTINUUM_MAX_ROOTS"] == _ffi.CONTINUUM_MAX_ROOTS
    assert consts["VX_FIT_MAX_PARAMS"] == _ffi.FIT_MAX_PARAMS
    assert consts["VX_PARAM_COUNT"] == _ffi.PARAM_COUNT == len(enums.Param)
    version = "%d.%d.%d" % tuple(int(consts["VX_VERSION_" + k])
                                 for k in ("MAJOR", "MINOR", "PATCH"))
    assert vertex.version() == version == vertex.__version__


def _declarations():
    """name -> (returns void, parameter count) of every VX_API function."""
    decls = {}
    for path in glob.glob(os.path.join(SOURCE_ROOT, "include", "vertex", "*.h")):
        text = open(path).read()
        text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
        for m in re.finditer(r"VX_API\s+([^;{]*?)\b(vx_\w+)\s*\(([^)]*)\)\s*;", text, re.S):
            ret, name, params = m.group(1).strip(), m.group(2), m.group(3).strip()
            n = 0 if params in ("", "void") else params.count(",") + 1
            decls[name] = (ret == "void", n)
    return decls


def test_every_public_function_is_bound():
    decls = _declarations()
    assert len(decls) > 100
    assert set(decls) - _ffi.NOT_BOUND == set(_ffi.PROTOTYPES)
    for name, (void, n) in decls.items():
        if name in _ffi.NOT_BOUND:
            continue
        res, args = _ffi.PROTOTYPES[name]
        assert (res is None) == void, name
        assert len(args) == n, name


def test_library_is_the_build_tree_one():
    assert os.path.realpath(vertex.library_path) == os.path.realpath(
        os.environ.get("VERTEX_LIBRARY", vertex.library_path))


def test_every_public_name_is_documented():
    """help() works everywhere: every public class, function, method and
    property of the package has a docstring."""
    import inspect
    missing = []
    for name in vertex.__all__:
        obj = getattr(vertex, name)
        if inspect.ismodule(obj) or isinstance(obj, (str, dict)):
            continue
        if not (obj.__doc__ or "").strip():
            missing.append(name)
        if inspect.isclass(obj):
            for k, v in vars(obj).items():
                if k.startswith("_"):
                    continue
                f = v if isinstance(v, property) else getattr(v, "__func__", v)
                if (isinstance(v, property) or inspect.isfunction(f)) and not (
                        f.__doc__ or "").strip():
                    missing.append("%s.%s" % (name, k))
    assert not missing, missing
