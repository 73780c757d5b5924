"""Shared machinery: handle ownership, option records over the C options
structs, and conversions of the small value types."""
import collections
import ctypes
import math

import numpy as np

from . import _ffi

__all__ = ["Handle", "Resource", "Options", "Nematic", "nematic", "c_nematic", "tensor",
           "c_tensor", "record", "as_doubles", "as_sizes", "darray_ptr"]


# ----------------------------------------------------------------------------
# ownership

class Handle:
    """One C handle: its pointer and destroy function. free() is idempotent,
    so a handle is destroyed exactly once whatever calls it (close(), a
    context manager, __del__, the cascade of an owner). ``dependents`` are
    handles that borrow this one (a protocol borrows its network): they are
    freed first."""

    __slots__ = ("ptr", "destroy", "dependents", "on_free")

    def __init__(self, ptr, destroy):
        self.ptr = ptr
        self.destroy = destroy
        self.dependents = []
        self.on_free = None

    def free(self):
        deps, self.dependents = self.dependents, []
        for dep in deps:
            dep.free()
        ptr, self.ptr = self.ptr, None
        if ptr:
            if self.on_free is not None:
                cb, self.on_free = self.on_free, None
                cb()
            self.destroy(ptr)

    def add_dependent(self, handle):
        self.dependents = [d for d in self.dependents if d.ptr]
        self.dependents.append(handle)

    def remove_dependent(self, handle):
        self.dependents = [d for d in self.dependents if d.ptr and d is not handle]


class Resource:
    """Base of the classes that own a C handle (Network, Solver, Protocol,
    Analyser, VtkSeries): close(), context manager, a safe __del__.

    Closing an object first closes the objects that borrow it (closing a
    network closes the protocols running on it); using a closed object
    raises ValueError. __del__ frees what close() would, and is a no-op
    after close()."""

    _handle = None
    _kind = "object"

    def _adopt(self, ptr, destroy):
        self._handle = Handle(ptr, destroy)

    @property
    def _ptr(self):
        h = self._handle
        if h is None or not h.ptr:
            raise ValueError("operation on a closed %s" % self._kind)
        return h.ptr

    @property
    def closed(self):
        """True after close() (or when the object never got a handle)."""
        h = self._handle
        return h is None or not h.ptr

    def close(self):
        """Free the C object now (and first everything that borrows it).
        Calling it again does nothing."""
        h = self._handle
        if h is not None:
            h.free()

    def __enter__(self):
        self._ptr  # refuse a closed object
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def __del__(self):
        h = self.__dict__.get("_handle")
        if h is not None:
            try:
                h.free()
            except Exception:  # pragma: no cover - interpreter shutdown
                pass


# ----------------------------------------------------------------------------
# options records

class Options:
    """Attribute and keyword access to the fields of a C options struct.

    ``Options(**fields)`` starts from the struct's C defaults (its
    ``_init()`` function) and sets the fields given; an unknown name is a
    TypeError. Enum fields take a member, its value or its name; flags take
    a bool. Subclasses set ``_struct``, ``_init`` (the C name), ``_fields``
    (name -> one-line description with units), ``_enums`` and ``_bools``.
    """

    _struct = None
    _init = None
    _fields = {}
    _enums = {}
    _bools = frozenset()
    _nested = {}

    def __init__(self, **fields):
        c = self._struct()
        self._fill_defaults(c)
        object.__setattr__(self, "_c", c)
        # nested options are pointers in C (since 0.3: no options struct by
        # value in another); this object owns the structs they point at
        object.__setattr__(self, "_subs", {name: sub() for name, sub in self._nested.items()})
        self._point()
        self.update(**fields)

    def _point(self, adopt=False):
        """Point the C struct's nested pointers at the structs of this
        object. With ``adopt``, first copy what they point at (the C
        library's copies after a get_options call) into them."""
        for name, sub in self._subs.items():
            ptr = getattr(self._c, name)
            if adopt and ptr and ctypes.addressof(ptr.contents) != ctypes.addressof(sub._c):
                ctypes.memmove(ctypes.addressof(sub._c), ctypes.addressof(ptr.contents),
                               ctypes.sizeof(sub._c))
            setattr(self._c, name, ctypes.pointer(sub._c))

    @classmethod
    def _fill_defaults(cls, c):
        getattr(_ffi.lib, cls._init)(ctypes.byref(c))

    @classmethod
    def _wrap(cls, c):
        """A view of an existing struct (a nested options struct)."""
        obj = cls.__new__(cls)
        object.__setattr__(obj, "_c", c)
        object.__setattr__(obj, "_subs", {})
        return obj

    @classmethod
    def coerce(cls, value):
        """An instance from None (defaults), a dict of fields or an instance."""
        if value is None:
            return cls()
        if isinstance(value, cls):
            return value
        if isinstance(value, dict):
            return cls(**value)
        raise TypeError("expected a %s or a dict of its fields, got %r" % (cls.__name__, value))

    def update(self, **fields):
        for name, value in fields.items():
            if name not in self._fields and name not in self._nested:
                raise TypeError("unknown %s option %r (known: %s)" % (
                    type(self).__name__, name, ", ".join(self.names())))
            setattr(self, name, value)
        return self

    @classmethod
    def names(cls):
        return list(cls._fields) + list(cls._nested)

    def __getattr__(self, name):
        if name.startswith("_"):
            raise AttributeError(name)
        if name in type(self)._nested:
            return self._subs[name]
        if name not in type(self)._fields:
            raise AttributeError("%s has no option %r" % (type(self).__name__, name))
        value = getattr(self._c, name)
        if name in self._enums:
            return self._enums[name].of(value)
        if name in self._bools:
            return bool(value)
        return value

    def __setattr__(self, name, value):
        cls = type(self)
        if name in cls._nested:
            sub = cls._nested[name]
            view = self._subs[name]
            if isinstance(value, dict):
                view.update(**value)
            elif isinstance(value, sub):
                ctypes.memmove(ctypes.addressof(view._c), ctypes.addressof(value._c),
                               ctypes.sizeof(value._c))
            else:
                raise TypeError("%s must be a %s or a dict of its fields, got %r" % (
                    name, sub.__name__, value))
            return
        if name not in cls._fields:
            raise AttributeError("%s has no option %r (known: %s)" % (
                cls.__name__, name, ", ".join(cls.names())))
        if name in cls._enums:
            value = int(cls._enums[name].of(value))
        elif name in cls._bools:
            value = int(bool(value))
        setattr(self._c, name, value)

    def as_dict(self):
        """Every field (nested options as dicts)."""
        out = {}
        for name in self._fields:
            out[name] = getattr(self, name)
        for name in self._nested:
            out[name] = getattr(self, name).as_dict()
        return out

    def copy(self):
        new = type(self)()
        ctypes.memmove(ctypes.addressof(new._c), ctypes.addressof(self._c), ctypes.sizeof(self._c))
        for name, sub in self._subs.items():
            ctypes.memmove(ctypes.addressof(new._subs[name]._c), ctypes.addressof(sub._c),
                           ctypes.sizeof(sub._c))
        new._point()
        return new

    def __eq__(self, other):
        if type(other) is not type(self):
            return NotImplemented
        return _eq(self.as_dict(), other.as_dict())

    def __repr__(self):
        return "%s(%s)" % (type(self).__name__, ", ".join(
            "%s=%r" % kv for kv in self.as_dict().items()))

    @classmethod
    def defaults(cls):
        """The C defaults as a dict."""
        return cls().as_dict()

    @classmethod
    def describe(cls, indent="    "):
        """One line per field: name, C default and meaning (for docstrings)."""
        d = cls.defaults()
        lines = []
        for name, text in cls._fields.items():
            value = d[name]
            if isinstance(value, float) and math.isnan(value):
                shown = "nan"
            elif hasattr(value, "name") and not isinstance(value, bool):
                shown = repr(value.name.lower())
            else:
                shown = repr(value)
            lines.append("%s%s=%s: %s" % (indent, name, shown, text))
        for name, sub in cls._nested.items():
            lines.append("%s%s: a %s or a dict of its fields:" % (indent, name, sub.__name__))
            lines.append(sub.describe(indent + "    " + name + "."))
        return "\n".join(lines)


def _eq(a, b):
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_eq(a[k], b[k]) for k in a)
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b


def document(cls, intro):
    """Set a class docstring from ``intro`` and the table of its fields
    with the C defaults, computed when the module is imported (so help()
    always shows the defaults of the library actually loaded)."""
    cls.__doc__ = intro.rstrip() + "\n\n    Fields (C defaults):\n\n" + cls.describe("    ") + "\n"
    return cls


# ----------------------------------------------------------------------------
# value types

class Nematic(collections.namedtuple("Nematic", "xx xy")):
    """A symmetric traceless 2x2 tensor [[xx, xy], [xy, -xx]] (vx_nematic):
    elongation Q, shear rate V~, shear stress Sigma~. ``norm`` is
    sqrt(xx^2 + xy^2), ``angle`` atan2(xy, xx)/2 [rad]; ``matrix()`` the
    2x2 array. np.asarray(n) is [xx, xy]."""

    __slots__ = ()

    @property
    def norm(self):
        """sqrt(xx^2 + xy^2)."""
        return math.hypot(self.xx, self.xy)

    @property
    def angle(self):
        """Axis angle atan2(xy, xx) / 2 [rad]."""
        return 0.5 * math.atan2(self.xy, self.xx)

    def matrix(self):
        """The 2x2 array [[xx, xy], [xy, -xx]]."""
        return np.array([[self.xx, self.xy], [self.xy, -self.xx]])


def nematic(c):
    return Nematic(c.xx, c.xy)


def c_nematic(value):
    """A VxNematic from a Nematic, a pair (xx, xy) or None (0)."""
    if value is None:
        return _ffi.VxNematic(0.0, 0.0)
    if isinstance(value, _ffi.VxNematic):
        return value
    xx, xy = value
    return _ffi.VxNematic(float(xx), float(xy))


def tensor(c):
    """A vx_tensor as a 2x2 array [[xx, xy], [yx, yy]]."""
    return np.array([[c.xx, c.xy], [c.yx, c.yy]])


def c_tensor(value):
    """A VxTensor from a 2x2 array-like."""
    a = np.asarray(value, dtype=float)
    if a.shape != (2, 2):
        raise ValueError("a 2x2 tensor is needed, got shape %s" % (a.shape,))
    return _ffi.VxTensor(a[0, 0], a[0, 1], a[1, 0], a[1, 1])


def record(c, skip=("struct_size",)):
    """The fields of a result struct as a dict of Python values (nested
    structs converted: nematics to Nematic, tensors to 2x2 arrays, arrays
    to numpy arrays)."""
    out = {}
    for name, _t in type(c)._fields_:
        if name in skip:
            continue
        out[name] = _value(getattr(c, name))
    return out


def _value(v):
    if isinstance(v, _ffi.VxNematic):
        return nematic(v)
    if isinstance(v, _ffi.VxTensor):
        return tensor(v)
    if isinstance(v, ctypes.Array):
        return np.array([_value(x) for x in v])
    if isinstance(v, ctypes.Structure):
        return record(v)
    return v


# ----------------------------------------------------------------------------
# arrays for the C side

_DP = ctypes.POINTER(ctypes.c_double)
_SP = ctypes.POINTER(ctypes.c_size_t)


def as_doubles(x, shape=None, name="array"):
    """A C-contiguous float64 copy or view of x, optionally of a fixed shape."""
    a = np.ascontiguousarray(x, dtype=np.float64)
    if shape is not None and a.shape != shape:
        raise ValueError("%s must have shape %s, got %s" % (name, shape, a.shape))
    return a


def as_sizes(x):
    a = np.ascontiguousarray(x, dtype=np.uintp)
    return a


def darray_ptr(a):
    """The data pointer of a float64 array (None for None)."""
    if a is None:
        return None
    return a.ctypes.data_as(_DP)


def sarray_ptr(a):
    if a is None:
        return None
    return a.ctypes.data_as(_SP)
