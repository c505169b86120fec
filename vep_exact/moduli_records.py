"""The record layout of moduli results: one dict per amplitude, the keys every output of the moduli uses.

Shared by :class:`vep_exact.cycle_moduli.ModuliResult` and :class:`vep_exact.certify.CertifiedModuliResult`
(``vep moduli --json`` and ``--csv`` print these records).
"""

from __future__ import annotations

import numpy as np

__all__ = ["moduli_records"]


def moduli_records(gamma, storage, loss, error_estimate, U_m):
    """``[{"gamma", "storage_modulus", "loss_modulus", "error_estimate", "U_m"}, ...]``, one per amplitude.

    Examples
    --------
    >>> recs = moduli_records([0.5, 2.0], [1.0, 0.4], [0.1, 0.2], [0.0, 0.0], [0.5, 1.0])
    >>> [{k: float(v) for k, v in r.items()} for r in recs]  # doctest: +NORMALIZE_WHITESPACE
    [{'gamma': 0.5, 'storage_modulus': 1.0, 'loss_modulus': 0.1, 'error_estimate': 0.0, 'U_m': 0.5},
     {'gamma': 2.0, 'storage_modulus': 0.4, 'loss_modulus': 0.2, 'error_estimate': 0.0, 'U_m': 1.0}]
    """
    return [{"gamma": g, "storage_modulus": s, "loss_modulus": l, "error_estimate": e, "U_m": u}
            for g, s, l, e, u in zip(np.atleast_1d(gamma), np.atleast_1d(storage), np.atleast_1d(loss),
                                     np.atleast_1d(error_estimate), np.atleast_1d(U_m))]
