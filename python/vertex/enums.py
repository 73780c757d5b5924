"""The C enumerations as Python enums (same values as the headers; the test
suite compares them with tests/python/abi.c).

Every function of the package that takes one of these also accepts its
lower-case name as a string ("newton", "pure_shear", "dual", ...) or the
integer value.
"""
import enum

__all__ = ["BoxMode", "Method", "Ordering", "Fallback", "Dynamics", "Phase", "EventType",
           "EventClass", "Triangulation", "Integration", "Rearrangement", "VtkField",
           "ContinuumKind", "Param", "TABLE1"]


class _Named(enum.IntEnum):
    @classmethod
    def of(cls, value):
        """The member for a member, its value or its name (case-insensitive)."""
        if isinstance(value, cls):
            return value
        if isinstance(value, str):
            try:
                return cls[value.upper()]
            except KeyError:
                raise ValueError("%r is not a %s; one of %s" % (
                    value, cls.__name__, ", ".join(m.name.lower() for m in cls))) from None
        return cls(value)


class BoxMode(_Named):
    """vx_box_mode: boundary condition of the periodic box."""
    FIXED = 0         #: box constant in time
    PURE_SHEAR = 1    #: Lx = Lx0 e^rho, Ly = Ly0 e^-rho, rate = V~xx [1/tau]
    SIMPLE_SHEAR = 2  #: Lees-Edwards skew ds/dt = 2 v0 Ly, rate = v0 = V~xy [1/tau]


class Method(_Named):
    """vx_method: force-balance method of a Solver."""
    NEWTON = 0
    FIRE = 1
    BFGS = 2
    CG = 3
    FIRE2 = 4


class Ordering(_Named):
    """vx_ordering: fill-reducing ordering of the Newton method."""
    AUTO = 0
    AMD = 1
    METIS = 2
    NATURAL = 3


class Fallback(enum.IntFlag):
    """vx_fallback: bits of RelaxStats.fallbacks."""
    SHIFT = 1
    FIRE = 2
    SADDLE = 4
    ROUNDOFF = 8
    GAUSS_NEWTON = 16


class Dynamics(_Named):
    """vx_dynamics: how vertices follow the tensions and the box."""
    QUASISTATIC = 0  #: force balance after every change (the paper's model)
    OVERDAMPED = 1   #: xi dR/dt = -dW/dR, explicit Euler


class Phase(_Named):
    """vx_phase: when a protocol observer is called."""
    START = 0
    RELAXED = 1
    TOPOLOGY = 2
    STEP_END = 3
    RETRY = 4


class EventType(_Named):
    """vx_event_type: kind of a logged topology event."""
    T1 = 0
    T1_REVERTED = 1
    EXTRUSION = 2
    DIVISION = 3
    MERGE = 4
    SPLIT = 5


class EventClass(_Named):
    """vx_event_class: how the shear decomposition books an event."""
    EXTRUSION = 0
    T1 = 1
    DIVISION = 2


class Triangulation(_Named):
    """vx_triangulation: the triangulation of an Analyser."""
    DUAL = 1
    SUBCELLULAR = 2


class Integration(_Named):
    """vx_integration: time integration of an Analyser."""
    GAUSS = 0
    FIRST_ORDER = 1


class Rearrangement(_Named):
    """vx_rearrangement: class of a topology change fed to an Analyser."""
    T1 = 0
    EXTRUSION = 1
    DIVISION = 2


class VtkField(enum.IntFlag):
    """vx_vtk_field: fields of a .vtp file (bit mask)."""
    AREA = 1 << 0
    PERIMETER = 1 << 1
    SHAPE_INDEX = 1 << 2
    ELONGATION = 1 << 3
    SIDES = 1 << 4
    CELL_ID = 1 << 5
    BONDS = 1 << 6
    ALL = (1 << 7) - 1


class ContinuumKind(_Named):
    """vx_continuum_kind: constitutive law of a continuum model."""
    LINEAR = 0
    NONLINEAR = 1
    ANISOTROPIC_LINEAR = 2
    ANISOTROPIC_NONLINEAR = 3


class Param(_Named):
    """vx_continuum_param: parameters a continuum fit can vary."""
    MU_S = 0
    K1 = 1
    K3 = 2
    PSI = 3
    LAMBDA0 = 4
    ZETA = 5
    K2 = 6
    GAMMA0 = 7
    GAMMA1 = 8
    DELTA0 = 9
    LAMBDA1 = 10
    LAMBDA2 = 11
    LAMBDA3 = 12
    LAMBDA5 = 13
    XI0 = 14
    XI1 = 15
    CHI0 = 16
    BETA1 = 17
    BETA2 = 18
    BETA3 = 19
    BETA4 = 20


#: Paper Table I (VX_TABLE1_*, dimensionless units K = A0 = tau_Lambda = 1):
#: the library's documented defaults are these values.
TABLE1 = {
    "K": 1.0, "A0": 1.0, "Gamma": 0.04, "Lambda0": 0.12, "DeltaLambda": 0.06,
    "Sigma_a": 0.04, "dt": 0.01, "tau": 1.0,
}
