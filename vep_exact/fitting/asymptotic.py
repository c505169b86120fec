"""The large-amplitude coefficient C of the storage modulus, G' ~ C mu (U_Y/gamma)^(3/2), for the fits.

One computation of C exists in the library, :mod:`vep_exact.asymptotes`
(it corrects eq. ``eq:Gsecondhigh`` of the paper: for the Heaviside yield
function C = 16/(3 pi), not the printed 4/pi, docs/errata.md); the fits
and their recipe read it from there through this module.
"""

from __future__ import annotations

from ..asymptotes import HEAVISIDE_COEFFICIENT, PRINTED_COEFFICIENT, asymptotic_coefficient, coefficient_of

__all__ = ["asymptotic_coefficient", "coefficient_of", "HEAVISIDE_COEFFICIENT", "PRINTED_COEFFICIENT"]
