"""``vep fit FILE... --protocol P``: one material fitted to data files of any protocol, with intervals.

Each file is read by :func:`vep_exact.instruments.read_measurements` (plain CSV or text, TA
Instruments TRIOS "Export to LIMS" text, Anton Paar RheoCompass CSV, the library's own .laos and
sweep files; the protocol detected from the columns or given per file), then every data set is
fitted together by :func:`vep_exact.fitting.fit_measurements` (one material shared by all) or, with
``--each``, each file on its own (side by side with ``--jobs``).  Every free parameter gets an
interval at ``--level`` (default 0.95): the profile likelihood by default, the covariance or a
residual bootstrap on request; a parameter the data do not identify gets ``null`` at the open
side and a sentence in ``identifiability``.

The JSON record (``--json``): ``yield_function``, each parameter under its name (``mu``, ``eta``,
``U_Y``, ``U_y`` or ``n``), ``<name>_interval`` = [lower, upper], ``<name>_stderr``, ``interval``
(the method), ``level``, ``identifiability`` ({name: sentence}), ``not_identified``, ``rss``,
``aic``, ``bic``, ``n_data``, ``success``, ``message``, ``notes`` and ``data_sets`` (file,
protocol, points, estimated noise, reader's notes).  With ``--each``: a list of such records.
"""

from __future__ import annotations

import math

from ..errors import InvalidParameter

__all__ = ["read_files", "fit_files", "record", "interval_keys"]

INTERVALS = ("profile", "covariance", "bootstrap")


def _protocols(files, protocols):
    """One protocol (or None: detected) per file: none given, one for every file, or one per file."""
    from ..measurement import PROTOCOLS

    given = [p for item in protocols for p in item.split(",") if p.strip()]
    given = [None if p.strip() == "auto" else p.strip() for p in given]
    for p in given:
        if p is not None and p not in PROTOCOLS:
            raise InvalidParameter(f"--protocol {p!r} must be auto or one of {', '.join(PROTOCOLS)}")
    if not given:
        return [None] * len(files)
    if len(given) == 1:
        return given * len(files)
    if len(given) != len(files):
        raise InvalidParameter(f"{len(given)} --protocol values for {len(files)} files: give one for every file "
                               "(in order), or one for all")
    return given


def read_files(files, protocols=(), *, strain_unit=None, frequency_unit=None, strain_convention="engineering",
               omega=None):
    """[(file, [Measurement, ...])] of every file, its protocol given or detected.

    Examples
    --------
    >>> import os, tempfile
    >>> path = os.path.join(tempfile.mkdtemp(), "flow.csv")
    >>> with open(path, "w") as fh:
    ...     _ = fh.write("rate,stress\\n0.1,40.3\\n1,43\\n10,70\\n")
    >>> [(name, ms)] = read_files([path])
    >>> os.path.basename(name), [m.protocol for m in ms], ms[0]["stress"].tolist()
    ('flow.csv', ['flow'], [40.3, 43.0, 70.0])
    """
    from ..instruments import read_measurements

    out = []
    for f, p in zip(files, _protocols(files, protocols)):
        ms = read_measurements(f, p, strain_unit=strain_unit, frequency_unit=frequency_unit,
                               strain_convention=strain_convention, omega=omega)
        out.append((f, ms))
    return out


def _intervals(fit, method, level, n_boot, seed, executor, progress):
    """({name: [lower, upper]}, {name: sentence}) of the free parameters; fixed ones get [value, value]."""
    p = fit.params
    out = {k: [v, v] for k, v in p.items() if k not in fit.free}
    sentences = {}
    if method == "profile":
        from ..fitting import identifiability

        ident = identifiability(fit, level=level)
        for k in fit.free:
            pr = ident.profile[k]
            lo = pr.lower if pr.lower_status == "found" or pr.lower_status == "bound" else None
            hi = pr.upper if pr.upper_status == "found" or pr.upper_status == "bound" else None
            out[k] = [lo, hi]
            sentences[k] = ident.sentences.get(k, pr.status)
        for a, b, rho in ident.correlated_pairs():
            sentences[f"{a},{b}"] = f"{a} and {b} are strongly correlated (rho = {rho:.3f})"
        return out, sentences
    if method == "bootstrap":
        from ..fitting import bootstrap

        b = bootstrap(fit, n=n_boot, seed=seed, level=level, executor=executor, progress=progress)
        for k, (lo, hi) in b.intervals().items():
            out[k] = [lo, hi]
        for k in fit.free:
            sentences[k] = "not identified" if k in _not_identified(fit) else "identified"
        return out, sentences
    from statistics import NormalDist

    q = NormalDist().inv_cdf(0.5 + level / 2)
    for k in fit.free:
        s = fit.stderr.get(k, math.inf)
        out[k] = [None, None] if not math.isfinite(s) else [p[k] - q * s, p[k] + q * s]
        sentences[k] = "not identified" if k in _not_identified(fit) else "identified (covariance)"
    return out, sentences


def _not_identified(fit):
    return tuple(getattr(fit, "not_identified", ()))


def interval_keys(fit, method="profile", level=0.95, *, n_boot=200, seed=0, executor=None, progress=None):
    """Each parameter under its name, ``<name>_interval`` and ``<name>_stderr``, ``interval``, ``level`` and
    ``identifiability``: the keys every fit record of the command carries (a sweep fit's too)."""
    if method not in INTERVALS:
        raise InvalidParameter(f"interval method {method!r} must be one of {', '.join(INTERVALS)}")
    if not 0 < level < 1:
        raise InvalidParameter(f"level={level!r} must be between 0 and 1")
    intervals, sentences = _intervals(fit, method, level, n_boot, seed, executor, progress)
    rec = {}
    for k, v in fit.params.items():
        rec[k] = v
        rec[f"{k}_interval"] = intervals[k]
        s = fit.stderr.get(k, 0.0)
        rec[f"{k}_stderr"] = s if math.isfinite(s) else None
    rec.update({"interval": method, "level": level, "identifiability": sentences})
    return rec


def record(fit, files, method="profile", level=0.95, *, n_boot=200, seed=0, executor=None, progress=None):
    """The JSON record of a fit (module docstring).

    Examples
    --------
    >>> import numpy as np
    >>> from vep_exact.fitting import fit_measurements
    >>> from vep_exact.measurement import Measurement
    >>> rate = np.geomspace(0.1, 10, 12)
    >>> f = fit_measurements([Measurement("flow", {"rate": rate, "stress": 40.0 + 3.0 * rate})], fix={"mu": 400.0})
    >>> r = record(f, ["flow.csv"], "covariance")
    >>> round(r["U_Y"], 12), round(r["eta"], 12), r["mu_interval"]
    (0.1, 3.0, [400.0, 400.0])
    """
    rec = {"yield_function": fit.yield_kind}
    rec.update(interval_keys(fit, method, level, n_boot=n_boot, seed=seed, executor=executor, progress=progress))
    rec.update({"free": list(fit.free), "not_identified": list(fit.not_identified), "rss": fit.rss, "aic": fit.aic, "bic": fit.bic,
                "n_data": fit.n_data, "success": bool(fit.success), "message": fit.message,
                "notes": list(fit.notes)})
    sources = [f for f, ms in files for _ in ms] if files and isinstance(files[0], tuple) else None
    rec["data_sets"] = [{"file": sources[i] if sources else m.source, "protocol": m.protocol, "points": len(m),
                         "noise": fit.noise[i], "notes": list(m.notes)}
                        for i, m in enumerate(fit.measurements)]
    return rec


def _fit_one(task, kind, fix, method, level, n_boot, seed):
    """One fit and its record (a top-level function, so a process pool can run it)."""
    from ..fitting import fit_measurements

    files = task
    ms = [m for _, group in files for m in group]
    fit = fit_measurements(ms, kind, fix=fix)
    return fit, record(fit, files, method, level, n_boot=n_boot, seed=seed)


def fit_files(read, kind, fix, method="profile", level=0.95, *, each=False, n_boot=200, seed=0, executor=None,
              progress=None):
    """[(fit, record)]: one joint fit of every file (or, with ``each``, one fit per file, on ``executor``).

    Examples
    --------
    >>> import numpy as np
    >>> from vep_exact.measurement import Measurement
    >>> rate = np.geomspace(0.1, 10, 12)
    >>> data = [("flow.csv", [Measurement("flow", {"rate": rate, "stress": 40.0 + 3.0 * rate})])]
    >>> [(fit, rec)] = fit_files(data, "heaviside", {"mu": 400.0}, "covariance")
    >>> rec["data_sets"][0]["file"], rec["data_sets"][0]["protocol"]
    ('flow.csv', 'flow')
    """
    from ..parallel import sweep

    tasks = [[item] for item in read] if each else [list(read)]
    return sweep(_fit_one, tasks, kind, fix, method, level, n_boot, seed, executor=executor,
                 progress=progress if len(tasks) > 1 else False, desc="fits", unit="fit")
