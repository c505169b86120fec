"""The yield-function families, one module each, and their registry.

Every family is a :class:`~vep_exact.families.base.YieldFunction` (the
protocol and the generic fallbacks live in :mod:`.base`); each family module
owns every closed form of its family.  The registry below is the one list of
families that the command line, the fits and the paper read:

>>> from vep_exact import families
>>> families.kinds()
('heaviside', 'linear', 'power', 'sin2', 'custom')
>>> families.make("power", U_Y=0.2, n=3)
PowerLaw(U_Y=0.2, n=3)
>>> families.parameters("linear")
('U_Y', 'U_y')

Adding a family is one new module here (a subclass of ``YieldFunction``
with ``kind``, ``parameters``, ``h``, ``plastic_branch`` and
``plastic_strain``) and one line in ``_FAMILIES``; a family defined
elsewhere joins the registry with :func:`register`
(tests/families/test_new_family.py does both).
"""

from __future__ import annotations

from ..errors import InvalidParameter
from .base import YieldFunction
from .custom import CustomYield
from .heaviside import Heaviside
from .linear import Linear
from .power import PowerLaw
from .sin2 import Sin2

__all__ = ["YieldFunction", "Heaviside", "Linear", "PowerLaw", "Sin2", "CustomYield",
           "kinds", "builtin_kinds", "family", "parameters", "defaults", "make", "register"]

# kind -> (class, defaults of the parameters other than U_Y): the one list of families
_FAMILIES = {
    "heaviside": (Heaviside, {}),
    "linear": (Linear, {"U_y": 0.0}),
    "power": (PowerLaw, {"n": 2.0}),
    "sin2": (Sin2, {}),
    "custom": (CustomYield, {}),
}


def kinds() -> tuple:
    """Every registered kind, in registry order.

    Examples
    --------
    >>> kinds()[:4]
    ('heaviside', 'linear', 'power', 'sin2')
    >>> "custom" in kinds()
    True
    """
    return tuple(_FAMILIES)


def builtin_kinds() -> tuple:
    """The kinds whose parameters are numbers (every kind but ``custom``, which takes a formula).

    Examples
    --------
    >>> builtin_kinds()
    ('heaviside', 'linear', 'power', 'sin2')
    """
    return tuple(k for k, (cls, _) in _FAMILIES.items() if "U_Y" in cls.parameters)


def family(kind: str) -> type:
    """The class of a registered kind.

    Examples
    --------
    >>> family("power").__name__
    'PowerLaw'
    """
    try:
        return _FAMILIES[kind][0]
    except KeyError:
        raise InvalidParameter(f"yield function kind={kind!r} must be one of {', '.join(_FAMILIES)}") from None


def parameters(kind: str) -> tuple:
    """The constructor parameters of a kind, in order.

    Examples
    --------
    >>> parameters("linear"), parameters("power")
    (('U_Y', 'U_y'), ('U_Y', 'n'))
    """
    return family(kind).parameters


def defaults(kind: str) -> dict:
    """Defaults of the parameters of a kind other than U_Y (e.g. ``{"n": 2.0}`` for ``power``).

    Examples
    --------
    >>> defaults("power")
    {'n': 2.0}
    """
    family(kind)
    return dict(_FAMILIES[kind][1])


def make(kind: str, **params) -> YieldFunction:
    """A yield function of ``kind`` from its parameters by name; missing shape parameters take their defaults.

    >>> make("linear", U_Y=1, U_y=0.5)
    Linear(U_Y=1, U_y=0.5)
    """
    cls = family(kind)
    unknown = sorted(set(params) - set(cls.parameters))
    if unknown:
        raise InvalidParameter(f"{', '.join(unknown)} not a parameter of the {kind!r} yield function "
                               f"(it takes {', '.join(cls.parameters)})")
    given = {**defaults(kind), **{k: v for k, v in params.items() if v is not None}}
    missing = [p for p in cls.parameters if p not in given]
    if missing:
        raise InvalidParameter(f"the {kind!r} yield function needs {', '.join(missing)}")
    return cls(**given)


def register(kind: str, cls: type, defaults: dict | None = None) -> None:
    """Add the family ``cls`` to the registry under ``kind`` (its ``cls.kind``), with the defaults of its
    parameters other than U_Y; the command line, the fits and :func:`make` then know it.

    ``cls`` is a subclass of :class:`YieldFunction` whose ``parameters`` name its constructor keywords;
    a kind already registered is refused.

    Examples
    --------
    A new family: a subclass of a registered one with its own ``kind`` (removed
    again at the end, so that the registry is left as it was):

    >>> from vep_exact.families.power import PowerLaw
    >>> class Cubic(PowerLaw):
    ...     kind = "cubic"
    >>> register("cubic", Cubic, {"n": 3.0})
    >>> make("cubic", U_Y=1.0).n
    3.0
    >>> register("cubic", Cubic)
    Traceback (most recent call last):
    ...
    vep_exact.errors.InvalidParameter: yield function kind='cubic' is already registered
    >>> del _FAMILIES["cubic"]
    """
    if not (isinstance(cls, type) and issubclass(cls, YieldFunction)):
        raise InvalidParameter(f"cls={cls!r} must be a subclass of YieldFunction")
    if not isinstance(kind, str) or kind != cls.kind:
        raise InvalidParameter(f"kind={kind!r} must be the family's own kind ({cls.kind!r})")
    if kind in _FAMILIES:
        raise InvalidParameter(f"yield function kind={kind!r} is already registered")
    defaults = dict(defaults or {})
    unknown = sorted(set(defaults) - set(cls.parameters))
    if unknown or not cls.parameters:
        raise InvalidParameter(f"defaults {unknown} are not parameters of {cls.__name__} "
                               f"(it takes {', '.join(cls.parameters) or 'none'})")
    _FAMILIES[kind] = (cls, defaults)
