"""Sweeps across processes and clusters: any ``concurrent.futures.Executor``, output identical to the serial run.

Every sweep-shaped call (the moduli of many amplitudes, periodic cycles over many amplitudes, creep
under many stresses, waveforms, fits of many files) is split into chunks by a fixed rule that
depends on the inputs only (never on the executor or the number of workers); each chunk is one
ordinary call of the library, run wherever the executor puts it, and the results are put back in
input order.  So the output is the same, digit for digit, with ``executor=None`` (the chunks one
after the other in this process), a ``concurrent.futures.ProcessPoolExecutor``, a
``ThreadPoolExecutor``, ``dask.distributed``'s ``client.get_executor()`` or a Ray pool: no
scheduler of our own.  The chunks travel pickled: materials, yield functions and number contexts
pickle (a context by its precision).

Chunk sizes (:data:`CHUNK_MP`, :data:`CHUNK_FLOAT64`): at high precision each amplitude costs tens of
milliseconds or more, so chunks are small and the workers stay busy; in float64 a chunk is large
enough for the sweep interpolant of :mod:`vep_exact.amplitude_interpolant`.  A chunked sweep may
differ from one unchunked call of the same amplitudes within the error estimates (a general power
law's quadrature panels are split for the whole batch at once; the interpolant is fitted per
chunk): the chunked result is the reference the parallel runs reproduce exactly.

Progress (:mod:`vep_exact.progress`) advances by chunk.
"""

from __future__ import annotations

import concurrent.futures as cf

import numpy as np

from .errors import InvalidParameter
from .progress import progress_bar

__all__ = ["SerialExecutor", "chunks", "map_chunks", "sweep", "moduli_sweep", "periodic_cycles", "creeps",
           "CHUNK_MP", "CHUNK_FLOAT64"]

#: amplitudes per chunk at high precision
CHUNK_MP = 4
#: amplitudes per chunk in float64 (a multiple of cycle_moduli.CHUNK; >= amplitude_interpolant.AUTO_MIN)
CHUNK_FLOAT64 = 16384


class SerialExecutor(cf.Executor):
    """An executor that runs each task at once in the calling thread (the serial reference run).

    Examples
    --------
    >>> f = SerialExecutor().submit(pow, 2, 10)          # already run when submit returns
    >>> f.done(), f.result() == 2 ** 10
    (True, True)
    """

    def submit(self, fn, /, *args, **kwargs):
        """Run ``fn(*args, **kwargs)`` now, in this thread; a finished future holding its result or exception."""
        f = cf.Future()
        try:
            f.set_result(fn(*args, **kwargs))
        except BaseException as exc:  # noqa: BLE001 - handed to the caller through the future
            f.set_exception(exc)
        return f


def chunks(n, size):
    """[(start, stop)] covering range(n) in blocks of ``size`` (the last one shorter).

    Examples
    --------
    >>> chunks(10, 4)
    [(0, 4), (4, 8), (8, 10)]
    >>> sum(b - a for a, b in chunks(10, 4)) == 10
    True
    """
    if isinstance(size, bool) or not isinstance(size, (int, np.integer)) or size < 1:
        raise InvalidParameter(f"chunk={size!r} must be a positive integer (amplitudes per chunk)")
    size = int(size)
    return [(i, min(i + size, n)) for i in range(0, n, size)]


def map_chunks(fn, tasks, executor=None, progress=None, desc="vep", weights=None, unit="amplitude"):
    """``[fn(*task) for task in tasks]``, in order, each task submitted to ``executor`` (None: serially here).

    At most twice as many tasks as workers are in flight at once (a long sweep does not pickle every
    chunk up front); ``progress`` as in :mod:`vep_exact.progress`, advancing by ``weights[i]`` per task.

    Examples
    --------
    >>> from concurrent.futures import ThreadPoolExecutor
    >>> tasks = [(2, 3), (3, 2), (10, 0)]
    >>> with ThreadPoolExecutor(2) as ex:
    ...     out = map_chunks(pow, tasks, ex, progress=False)
    >>> out == [a ** b for a, b in tasks] == map_chunks(pow, tasks, progress=False)
    True
    """
    if executor is not None and not isinstance(executor, cf.Executor):
        raise InvalidParameter(f"executor={executor!r} must be a concurrent.futures.Executor (or None)")
    ex = executor if executor is not None else SerialExecutor()
    tasks = list(tasks)
    weights = [1] * len(tasks) if weights is None else list(weights)
    window = max(2, 2 * int(getattr(ex, "_max_workers", 0) or 4))
    out = [None] * len(tasks)
    with progress_bar(sum(weights), desc, progress, unit=unit) as bar:
        pending = {}
        nxt = 0
        while nxt < len(tasks) or pending:
            while nxt < len(tasks) and len(pending) < window:
                pending[ex.submit(fn, *tasks[nxt])] = nxt
                nxt += 1
            done, _ = cf.wait(list(pending), return_when=cf.FIRST_COMPLETED)
            for f in done:
                i = pending.pop(f)
                out[i] = f.result()   # a chunk's error is raised here, as the serial run would raise it
                bar.update(weights[i])
    return out


def sweep(fn, values, *args, executor=None, progress=None, desc="vep", unit="value", **kwargs):
    """``[fn(v, *args, **kwargs) for v in values]``, in order, one task per value on ``executor``.

    The generic sweep: waveforms over many amplitudes (``sweep(partial(waveform, material), gammas)``), fits
    of many files (``sweep(fit_file, paths)``), anything of one value; :func:`periodic_cycles` and
    :func:`creeps` are two of them.  ``fn`` must be picklable (a module-level function or a partial of one)
    for a process or cluster executor; high-precision numbers in the arguments and results travel as
    exact tuples.

    >>> from functools import partial
    >>> from vep_exact import Material, Linear
    >>> from vep_exact.cycle import cycle_amplitude
    >>> m = Material(1.0, 0.0, Linear(1.0, 0.5))
    >>> out = sweep(partial(cycle_amplitude, m), [0.3, 2.0])
    >>> out == [cycle_amplitude(m, 0.3), cycle_amplitude(m, 2.0)]
    True
    """
    values = list(values)
    out = map_chunks(_call, [(fn, _pack(v), _pack_object(args), _pack_object(kwargs)) for v in values], executor,
                     progress, desc, unit=unit)
    return [_unpack_object(r) for r in out]


def _call(fn, v, args, kwargs):
    return _pack_object(fn(_unpack(v), *_unpack_object(args), **_unpack_object(kwargs)))


def _pack_object(obj):
    """A result with its mp numbers (fields of dataclasses, arrays, lists, tuples, dicts) as exact tuples."""
    import dataclasses

    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return _Packed(type(obj), {f.name: _pack_object(getattr(obj, f.name)) for f in dataclasses.fields(obj)})
    if type(obj) is tuple:
        return tuple(_pack_object(v) for v in obj)
    if type(obj) is dict:
        return {k: _pack_object(v) for k, v in obj.items()}
    return _pack(obj)


def _unpack_object(obj):
    if isinstance(obj, _Packed):
        out = object.__new__(obj.cls)
        for k, v in obj.fields.items():
            object.__setattr__(out, k, _unpack_object(v))
        return out
    if type(obj) is tuple:
        return tuple(_unpack_object(v) for v in obj)
    if type(obj) is dict:
        return {k: _unpack_object(v) for k, v in obj.items()}
    return _unpack(obj)


class _Packed:
    """A dataclass instance taken apart for pickling (its class and its packed fields)."""

    def __init__(self, cls, fields):
        self.cls, self.fields = cls, fields


def _cycle_one(gamma, material, omega, ctx, dps, U0=None):
    from .cycle import periodic_cycle

    return periodic_cycle(material, gamma, omega, ctx=ctx, dps=dps, U0=U0)


def _creep_one(sigma, material, times, U0, ctx, dps):
    from .creep import creep

    return creep(material, sigma, times, U0=U0, ctx=ctx, dps=dps)


def periodic_cycles(material, gammas, omega=1, ctx=None, dps=None, *, U0=None, executor=None, progress=None):
    """[:func:`vep_exact.cycle.periodic_cycle` (material, gamma, omega, U0=U0) for gamma in gammas], in order,
    on ``executor`` (one task per amplitude).

    Examples
    --------
    >>> from vep_exact import Heaviside, Material
    >>> from vep_exact.cycle import periodic_cycle
    >>> m = Material(1.0, 0.0, Heaviside(1.0))
    >>> cycles = periodic_cycles(m, [0.5, 2.0])
    >>> [float(c.U_m) for c in cycles]                    # U_m = gamma below U_Y = 1, U_Y above
    [0.5, 1.0]
    >>> [float(c.U_m) for c in cycles] == [float(periodic_cycle(m, g).U_m) for g in (0.5, 2.0)]
    True
    """
    return sweep(_cycle_one, gammas, material, omega, ctx, dps, U0, executor=executor, progress=progress,
                 desc="cycles", unit="cycle")


def creeps(material, stresses, times, U0=0, ctx=None, dps=None, *, executor=None, progress=None):
    """[:func:`vep_exact.creep.creep` (material, sigma, times, U0) for sigma in stresses], in order, on
    ``executor`` (one task per stress).

    Examples
    --------
    >>> import math
    >>> from vep_exact import Heaviside, Material
    >>> m = Material(1.0, 1.0, Heaviside(1.0))           # yield stress mu U_Y = 1, lambda = eta/mu = 1
    >>> out = creeps(m, [2.0, 3.0], [0.0, 10.0])
    >>> [abs(float(r.yield_time) + math.log(1 - 1 / s)) < 1e-14 for r, s in zip(out, (2.0, 3.0))]
    [True, True]
    >>> [round(float(r.long_time_rate), 12) for r in out]   # (sigma - mu U_Y) / eta
    [1.0, 2.0]
    """
    return sweep(_creep_one, stresses, material, times, U0, ctx, dps, executor=executor, progress=progress,
                 desc="creep", unit="stress")


# ---------------------------------------------------------------- the moduli
class _Mpf(tuple):
    """An mpf as (digits of its context, its exact (sign, mantissa, exponent, bits) tuple): the mpf classes
    of a private mpmath context do not pickle, their tuples do; the receiver rebuilds the number in the
    package's context of those digits (:func:`vep_exact.context.mp`, one per precision and process)."""


def _pack(x):
    if hasattr(x, "_mpf_"):
        return _Mpf((x.context.dps, x._mpf_))
    if isinstance(x, np.ndarray) and x.dtype == object:
        out = np.empty(x.shape, dtype=object)
        out.ravel()[:] = [_pack(v) for v in x.ravel()]
        return out
    if isinstance(x, list):
        return [_pack(v) for v in x]
    return x


def _unpack(x, ctx=None):
    if isinstance(x, _Mpf):
        from .context import mp

        dps, t = x
        return mp(dps).mp.make_mpf(t)
    if isinstance(x, np.ndarray) and x.dtype == object:
        out = np.empty(x.shape, dtype=object)
        out.ravel()[:] = [_unpack(v) for v in x.ravel()]
        return out
    if isinstance(x, list):
        return [_unpack(v) for v in x]
    return x


_MP_FIELDS = ("gamma", "omega", "storage", "loss", "U_m", "mean_stress", "saturation_gap", "log_saturation_gap",
              "error_estimate", "storage_error", "loss_error")   # mp: the errors are mpf numbers too
#: the optional per-amplitude fields of a ModuliResult (None when not computed)
_OPTIONAL_FIELDS = ("mean_stress", "approach", "saturation_gap", "log_saturation_gap")


def _moduli_chunk(fn, material, gamma, omega, ctx, method):
    import dataclasses

    if not ctx.is_mp:
        return fn(material, gamma, omega=omega, ctx=ctx, method=method)
    r = fn(material, _unpack(gamma, ctx), omega=_unpack(omega, ctx), ctx=ctx, method=method)
    return dataclasses.replace(r, **{f: _pack(getattr(r, f)) for f in _MP_FIELDS})


def moduli_sweep(fn, material, gamma, omega=1, ctx=None, dps=None, method="auto", executor=None, progress=None,
                 chunk=None):
    """``fn`` = :func:`vep_exact.cycle_moduli.moduli` in chunks on ``executor`` (see the module docstring).

    ``chunk``: amplitudes per chunk (default :data:`CHUNK_MP` at high precision, :data:`CHUNK_FLOAT64`
    in float64).  Returns a result of ``fn``'s type and of the input's shape.

    Examples
    --------
    >>> import math
    >>> from concurrent.futures import ThreadPoolExecutor
    >>> from vep_exact import Heaviside, Material
    >>> from vep_exact.cycle_moduli import moduli
    >>> m = Material(1.0, 0.0, Heaviside(1.0))
    >>> with ThreadPoolExecutor(2) as ex:
    ...     r = moduli_sweep(moduli, m, [0.5, 2.0, 4.0], executor=ex, chunk=1, progress=False)
    >>> serial = moduli_sweep(moduli, m, [0.5, 2.0, 4.0], chunk=1)
    >>> r.storage.tolist() == serial.storage.tolist()             # digit for digit
    True
    >>> round(float(r.storage[0]), 12), round(float(r.storage[1]), 12)   # elastic: mu; G' = mu/2 at 2 U_Y
    (1.0, 0.5)
    >>> abs(float(r.loss[1]) - 1 / math.pi) < 1e-12                       # G'' = mu / pi at 2 U_Y, eta = 0
    True
    """
    from .context import as_context
    from .cycle import _gamma_array, _material

    material = _material(material)
    ctx = as_context(ctx, dps)
    if isinstance(gamma, str) or np.ndim(gamma) == 0:
        gamma = [gamma]
        scalar = True
    else:
        scalar = False
    g, shape = _gamma_array(gamma, ctx)   # validated here: a bad amplitude fails before any chunk runs
    flat = np.asarray(gamma, dtype=object).ravel() if ctx.is_mp else g
    size = chunk if chunk is not None else (CHUNK_MP if ctx.is_mp else CHUNK_FLOAT64)
    parts = chunks(len(g), size)
    om = _pack(omega) if ctx.is_mp else omega
    tasks = [(fn, material, (_pack(list(flat[a:b])) if ctx.is_mp else flat[a:b]), om, ctx, method) for a, b in parts]
    if scalar and not ctx.is_mp:   # one float64 amplitude: the plain call's (one-amplitude) path, the same digits
        tasks[0] = (fn, material, gamma[0], om, ctx, method)
    res = map_chunks(_moduli_chunk, tasks, executor, progress, desc="moduli", weights=[b - a for a, b in parts])
    if ctx.is_mp:
        import dataclasses

        res = [dataclasses.replace(r, **{f: _unpack(getattr(r, f), ctx) for f in _MP_FIELDS}) for r in res]
    if scalar:
        return res[0]

    def cat(field, dtype=None):
        return np.concatenate([np.atleast_1d(np.asarray(getattr(r, field), dtype=dtype)) for r in res]).reshape(shape)

    obj = object if ctx.is_mp else float
    methods = {r.method for r in res}
    optional = {f: (cat(f, object if f == "approach" else obj)
                    if all(getattr(r, f, None) is not None for r in res) else None)
                for f in _OPTIONAL_FIELDS if hasattr(res[0], f)}
    return type(res[0])(cat("gamma", obj), res[0].omega, cat("storage", obj), cat("loss", obj),
                        cat("error_estimate", obj), cat("U_m", obj), ctx, cat("storage_error", obj),
                        cat("loss_error", obj), "interpolated" if "interpolated" in methods else "direct",
                        **optional)
