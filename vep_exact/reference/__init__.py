"""An independent numerical reference: the model ODEs integrated with events.

This subpackage integrates the model equations *numerically*, sharing no closed
form with the exact engine.  It touches the yield function only through its
protocol's ``h(U, ctx)``, the thresholds ``U_y_in(ctx)``, ``U_Y_in(ctx)`` and
``clipped`` (never the loading branch or its strain), and the material only
through mu and eta.  It is what
the test suite holds the exact code against, and what a user can call for
histories the exact engine does not cover.

Equations (paper, eqs. ``def_P``, ``def_h``, ``eq-evol-u-smooth`` and
``eq:stresselasticviscous``)::

    dU/dt = epsdot (1 - h(U) H(U epsdot))        H(0) = 1
    sigma = mu U + eta epsdot

* strain control: epsdot(t) is given, sigma follows;
* stress control (eta > 0): epsdot = (sigma(t) - mu U) / eta.

No smoothing.  The right-hand side is piecewise smooth; the integration is cut
into *pieces* on each of which it is one fixed smooth branch:

``elastic``     |U| < U_y: dU/dt = epsdot (h = 0), whatever the sign of epsdot;
``unloading``   U epsdot < 0: dU/dt = epsdot;
``plastic``     loading (U epsdot >= 0) with |U| >= U_y: dU/dt = epsdot (1 - h(U));
``saturated``   loading with |U| >= U_Y and a clipped h (h = 1 there):
                dU/dt = 0.

A piece ends at an *event* (scipy ``solve_ivp`` events, or
:func:`mpmath.findroot` on the dense Taylor solution in the mp path):
|U| reaching U_y outwards, U crossing 0 while unloading, epsdot changing sign
(loading <-> unloading; epsdot = 0 counts as loading since H(0) = 1), |U|
reaching U_Y while loading a clipped h.  The integration restarts there on the
new branch; at an event on U the state is set to the exact threshold value (the
event *time* carries the integration error).  A sign change of epsdot inside
the elastic band |U| < U_y, and U crossing U_y inwards, do not change the
right-hand side and are not events.  For a non-clipped h (h > 1 above U_Y)
U_Y is a smooth fixed point, not a switch.

The strain is integrated along with U (d eps/dt = epsdot) so that the step-size
control resolves the imposed history even where dU/dt = 0 (saturated pieces).
scipy sees an event only as a sign change between the ends of a step; the dense
output is also sampled inside every step, so that a double crossing within one
step (U dipping through 0 and back) is caught too.  The solver works on the
state divided by its scale (atol / rtol), so tiny amplitudes keep their relative
accuracy.

The periodic cycle of :func:`moduli_reference` is found by iterating the
numerical period map with Steffensen acceleration; every value comes from the
integrator.

Limitations
    * Only the thresholds U_y, U_Y are switch points: a (custom) h with another
      discontinuity is integrated across it by the step-size control alone.
    * The mp path (``dps=``) uses mpmath's Taylor-series ``odefun``, which needs
      a right-hand side analytic along each piece and evaluable at a raised
      precision of the library's private context (write histories with
      ``m = vep_exact.mp(dps).mp``).  A power law with non-integer n loading
      from U = 0 is not analytic there: the series steps shrink and the run is
      slow (bound it with ``time_limit``).  Cost grows quickly with the length
      of the history; it is meant for short histories.
    * ``time_limit`` is checked between solver steps (every 64 right-hand-side
      calls in float64, 256 in mp), so a run stops shortly after the limit.

Modules
    :mod:`.events`        the branches, their events and the branch after an event
                          (pure, shared by both engines), and the :class:`Switch` record;
    :mod:`.scipy_engine`  the float64 engine (scipy ``solve_ivp`` with terminal events);
    :mod:`.mp_engine`     the mp engine (mpmath ``odefun``, events by ``findroot``);
    :mod:`.strain`, :mod:`.moduli`, :mod:`.stress`   the public functions, by scene;
    :mod:`.results`, :mod:`.checks`   the result records and the input checks.

scipy and mpmath are imported inside the functions, when a reference is computed.
"""

from .checks import METHODS
from .events import Switch
from .moduli import moduli_reference
from .results import ModuliReference, ReferenceResult, StressReferenceResult
from .strain import oscillation_reference, strain_history_reference
from .stress import creep_reference, stress_history_reference

__all__ = [
    "METHODS",
    "ReferenceResult",
    "StressReferenceResult",
    "ModuliReference",
    "Switch",
    "strain_history_reference",
    "oscillation_reference",
    "moduli_reference",
    "stress_history_reference",
    "creep_reference",
]
