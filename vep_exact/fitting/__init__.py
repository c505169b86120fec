"""Material parameters from measured data: the paper's graphical recipe and least-squares fits of every protocol.

Paper section "Comparison with experiments on emulsions and foams": mu is read
from the low-amplitude plateau of G', eta from the low-amplitude value (or the
minimum) of G'', and U_Y from the intersection of the G' plateau with its
large-amplitude power law G' ~ gamma^(-3/2).  Two corrections to the printed
text are built in (see docs/errata.md):

* the viscous loss modulus is ``eta * omega`` (sigma = mu U + eta d(eps)/dt
  with eps = gamma sin(omega t)); eqs. ``eq:G-low-amplitude`` and
  ``eq:Gsecondhigh`` print ``G'' = eta``, which holds only for omega = 1 rad/s;
* the large-amplitude asymptote of G' for the Heaviside yield function is
  ``G' ~ (16 / (3 pi)) mu (U_Y/gamma)^(3/2)`` (expand the exact
  ``G' = mu (x - sin x)/(2 pi)``, ``x = 4 asin(sqrt(U_Y/gamma))``, to order
  x^3), not the printed ``4/pi`` (eq. ``eq:Gsecondhigh``); for any yield
  function C = (sqrt(2)/pi) [4/3 + 2 int_0^1 sqrt(1 + F(x)) dx], F the loading
  strain in units of U_Y (eq. ``gamma_(U)``), and the plateau and the power
  law cross at gamma_c = C^(2/3) U_Y: the recipe returns U_Y = gamma_c / C^(2/3).

One module per step:

=========================  ================================================================================
:mod:`.asymptotic`         the large-amplitude coefficient C (:func:`asymptotic_coefficient`)
:mod:`.parameters`         kinds and parameter names (from the registry :mod:`vep_exact.families`), checks, internal coordinates
:mod:`.recipe`             the paper's recipe (:func:`recipe`, :class:`RecipeResult`)
:mod:`.model`              the exact moduli of a parameter set (:func:`model_moduli`)
:mod:`.solve`              residuals, Jacobian, starts, scipy.optimize.least_squares (sweeps)
:mod:`.covariance`         covariance by the delta method, stderr, AIC and BIC
:mod:`.fit`                :func:`fit_sweep`, :class:`FitResult`, :func:`compare_yield_functions`
:mod:`.plot`               :func:`plot_fit`, :func:`plot_comparison`
:mod:`.protocols`          one forward model per protocol, through the unit material
:mod:`.forward_waveform`   the strain- and stress-controlled waveforms of a measurement
:mod:`.starts`             crude starting values from each protocol's data
:mod:`.joint_problem`      residuals, weights and Jacobian of several data sets sharing one material
:mod:`.joint`              :func:`fit_measurements`, :class:`ProtocolFit`
:mod:`.likelihood`         the likelihood with one unknown noise variance per block of residuals
:mod:`.profile`            profile-likelihood intervals (:func:`profile_likelihood`)
:mod:`.identification`     identifiability of each parameter (:func:`identifiability`)
:mod:`.resampling`         residual-bootstrap intervals (:func:`bootstrap`)
:mod:`.bayes`              the posterior by emcee (:func:`posterior`; optional extra ``bayes``)
:mod:`.compare`            model comparison by AIC, BIC and held-out residuals (:func:`compare_models`)
:mod:`.plot_measurements`  data sets of every protocol with the models' predictions overlaid
=========================  ================================================================================

The solve uses scipy.optimize.least_squares directly, not lmfit.  lmfit's
Parameters would hold the bounds and the fixed/free flags, but not what makes
this fit work: the ratio coordinate U_y/U_Y (a bound that moves with U_Y),
the exact Jacobian columns of mu and eta (the model is linear in them), the
several starts in U_y/U_Y and the second start at a bound of n, and the
covariance of N residuals of non-zero weight mapped by the delta method.
Each would be code around lmfit's Minimizer; the fit would not be smaller,
and it would add a dependency.  scipy and matplotlib are imported only when
needed.
"""

from __future__ import annotations

from .asymptotic import HEAVISIDE_COEFFICIENT, PRINTED_COEFFICIENT, asymptotic_coefficient
from .fit import FitResult, compare_yield_functions, fit_sweep
from .joint import ProtocolFit, fit_measurements
from .model import model_moduli
from .parameters import YIELD_PARAMETERS, make_yield_function
from .plot import plot_fit
from .recipe import RecipeResult, recipe
from .profile import ProfileResult, profile_likelihood
from .identification import Identifiability, identifiability
from .resampling import BootstrapResult, bootstrap
from .bayes import PosteriorResult, posterior
from .compare import Comparison, UnitFormula, compare_models, fit_candidate
from .plot import plot_comparison

__all__ = [
    "asymptotic_coefficient",
    "HEAVISIDE_COEFFICIENT",
    "PRINTED_COEFFICIENT",
    "RecipeResult",
    "recipe",
    "FitResult",
    "fit_sweep",
    "compare_yield_functions",
    "make_yield_function",
    "model_moduli",
    "plot_fit",
    "YIELD_PARAMETERS",
    "fit_measurements",
    "ProtocolFit",
    "profile_likelihood",
    "ProfileResult",
    "identifiability",
    "Identifiability",
    "bootstrap",
    "BootstrapResult",
    "posterior",
    "PosteriorResult",
    "compare_models",
    "Comparison",
    "fit_candidate",
    "UnitFormula",
    "plot_comparison",
]
