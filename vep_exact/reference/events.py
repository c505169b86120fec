"""The branch and event logic of the reference, shared by the scipy and the mpmath engines.

Small and pure: it knows the four smooth branches of the right-hand side of
eq. ``eq-evol-u-smooth``, dU/dt = epsdot (1 - h(U) H(U epsdot)) with H(0) = 1,
which events end each branch, and which branch follows an event.  It touches
the yield function only through the thresholds U_y, U_Y and whether h is
clipped (h = 1 above U_Y), passed in as numbers of the engine's context.

``elastic``     |U| < U_y: dU/dt = epsdot (h = 0), whatever the sign of epsdot;
``unloading``   U epsdot < 0: dU/dt = epsdot;
``plastic``     loading (U epsdot >= 0) with |U| >= U_y: dU/dt = epsdot (1 - h(U));
``saturated``   loading with |U| >= U_Y and a clipped h: dU/dt = 0.

Events: |U| reaching U_y outwards ("yield+" / "yield-"), U crossing 0 while
unloading ("zero"), epsdot changing sign ("load" / "unload"; epsdot = 0 counts
as loading), |U| reaching U_Y while loading a clipped h ("saturation").  Every
event function is written to fire when it crosses from < 0 to >= 0.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Switch", "ELASTIC", "UNLOADING", "PLASTIC", "SATURATED", "MAX_STALLED_RESTARTS",
           "sgn", "classify", "events_of", "event_value", "after_event", "dU_dt"]

ELASTIC, UNLOADING, PLASTIC, SATURATED = "elastic", "unloading", "plastic", "saturated"

#: events in a row without progress in time before an engine gives up
MAX_STALLED_RESTARTS = 200


@dataclass(frozen=True)
class Switch:
    """A switch of branch: time, what happened, U there, and the branch entered.

    ``kind``: "yield+" / "yield-" (|U| reaches U_y outwards), "zero" (U crosses 0
    while unloading), "load" / "unload" (the strain rate changes sign),
    "saturation" (|U| reaches U_Y while loading a clipped h), "breakpoint" (the
    branch changes at one of the given times, a kink of the history).

    Examples
    --------
    >>> from vep_exact import Heaviside, Material
    >>> from vep_exact.reference import creep_reference
    >>> s = creep_reference(Material(1.0, 1.0, Heaviside(1.0)), 1.3, [0.0, 5.0]).switches[0]
    >>> isinstance(s, Switch), s.kind, s.U, s.mode
    (True, 'yield+', 1.0, 'saturated')
    """

    t: object
    kind: str
    U: object
    mode: str


def sgn(x) -> int:
    """Sign of x as -1, 0 or 1."""
    return 1 if x > 0 else (-1 if x < 0 else 0)


def classify(U, rate_sign, Uy, UY, clipped):
    """Branch (mode, sign) entered at state U when the strain rate has sign ``rate_sign`` next.

    rate_sign = 0 counts as loading (H(0) = 1).
    """
    a = abs(U)
    if a < Uy:
        return ELASTIC, 0
    sU = sgn(U) or (rate_sign or 1)
    if rate_sign != 0 and sU * rate_sign < 0:
        return UNLOADING, sU
    if clipped and a >= UY:
        return SATURATED, sU
    return PLASTIC, sU


def dU_dt(mode, rate, U, h):
    """dU/dt on a branch (eq. ``eq-evol-u-smooth``) at strain rate ``rate``; h(U) is called on plastic only."""
    if mode == PLASTIC:
        return rate * (1 - h(U))
    if mode == SATURATED:
        return 0 * rate
    return rate


def events_of(mode, sign, clipped):
    """Event specifications of a branch: (name, kind) with kind 'U' or 'rate'."""
    if mode == ELASTIC:
        return [("yield+", "U"), ("yield-", "U")]
    if mode == UNLOADING:
        return [("zero", "U"), ("load", "rate")]
    evs = [("unload", "rate")]
    if mode == PLASTIC and clipped:
        evs.append(("saturation", "U"))
    return evs


def event_value(name, sign, U, rate, Uy, UY, tiny):
    """Value of the event function ``name`` (fires from < 0 to >= 0); ``tiny`` stands in for rate = 0."""
    if name == "yield+":
        return U - Uy
    if name == "yield-":
        return -U - Uy
    if name == "zero":
        return -sign * U
    if name == "saturation":
        return sign * U - UY
    if name == "load":            # sign*rate from < 0 to >= 0 (rate = 0 is loading)
        g = sign * rate
        return g if g != 0 else tiny
    if name == "unload":          # sign*rate from >= 0 to < 0
        g = -sign * rate
        return g if g != 0 else -tiny
    raise AssertionError(name)


def after_event(name, mode, sign, U, Uy, UY, clipped):
    """(new U, new mode, new sign) after an event; U is set to the exact threshold on U-events."""
    if name == "yield+":
        U, rs = Uy, 1
    elif name == "yield-":
        U, rs = -Uy, -1
    elif name == "zero":
        U, rs = 0 * U, -sign
    elif name == "saturation":
        U, rs = sign * UY, sign
    elif name == "load":
        rs = sign
    elif name == "unload":
        rs = -sign
    else:  # pragma: no cover
        raise AssertionError(name)
    new_mode, new_sign = classify(U, rs, Uy, UY, clipped)
    return U, new_mode, new_sign
