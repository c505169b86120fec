"""Bounded stores kept across calls: per-material tables and sweep interpolants.

Several computations depend on the material only and cost far more than one evaluation:

* the power-law strain tables (``vep_exact.families.power_strain``), keyed by (n, number context),
  32 entries; each float64 table also keeps its refitted low-degree pieces (``float_pieces``);
* the float forms of the yield functions of the one-amplitude path (``vep_exact.moduli_scalar``),
  keyed by the yield function (family and parameters), 64 entries; the float form of a general
  power law also keeps the nodes and Lp values of the quadrature's part towards s = 0, per end point
  (at most 128);
* the fitted pieces of the float64 sweep interpolant (:mod:`vep_exact.amplitude_interpolant`), keyed by
  (the yield function scaled to U_Y ~ 1, a digest of the amplitudes, their number, the rules of the
  fit), 16 entries.

The keys hold everything the stored value depends on (family, parameters as given, precision,
the amplitudes themselves for an interpolant), so a stored value is exactly what a new
computation would give: results do not depend on the cache.  Each store is bounded and drops its
least recently used entry when full.  :func:`clear_cache` empties every store (to free memory, or
to time a first call); :func:`cache_info` reports their sizes and hits.
"""

from __future__ import annotations

import functools
import threading
from collections import OrderedDict

__all__ = ["BoundedStore", "memo", "clear_cache", "cache_info"]

_STORES = {}


class BoundedStore:
    """A least-recently-used mapping of at most ``maxsize`` entries (thread-safe), registered by name.

    Examples
    --------
    >>> store = BoundedStore("example.squares", 2)
    >>> [store.get(k, lambda k=k: k * k) for k in (3, 4, 3, 5)]
    [9, 16, 9, 25]
    >>> store.info() == {"size": 2, "maxsize": 2, "hits": 1, "misses": 3}   # 4 dropped: least recently used
    True
    """

    def __init__(self, name, maxsize):
        self.name = name
        self.maxsize = int(maxsize)
        self._data = OrderedDict()
        self._lock = threading.Lock()
        self.hits = 0
        self.misses = 0
        _STORES[name] = self

    def get(self, key, build):
        """The value stored under ``key``, or ``build()`` stored there (an unhashable key is not stored)."""
        try:
            with self._lock:
                value = self._data[key]
                self._data.move_to_end(key)
                self.hits += 1
                return value
        except KeyError:
            pass
        except TypeError:
            return build()
        value = build()
        with self._lock:
            self.misses += 1
            self._data[key] = value
            self._data.move_to_end(key)
            while len(self._data) > self.maxsize:
                self._data.popitem(last=False)
        return value

    def clear(self):
        with self._lock:
            self._data.clear()
            self.hits = self.misses = 0

    def info(self):
        return {"size": len(self._data), "maxsize": self.maxsize, "hits": self.hits, "misses": self.misses}


class _LruStore:
    """A functools.lru_cache registered as a store."""

    def __init__(self, name, fn):
        self.name = name
        self.fn = fn
        _STORES[name] = self

    def clear(self):
        self.fn.cache_clear()

    def info(self):
        i = self.fn.cache_info()
        return {"size": i.currsize, "maxsize": i.maxsize, "hits": i.hits, "misses": i.misses}


def memo(name, maxsize):
    """``functools.lru_cache(maxsize)`` registered under ``name``, so that :func:`clear_cache` empties it.

    Examples
    --------
    >>> @memo("example.cube", 8)
    ... def cube(x):
    ...     return x ** 3
    >>> cube(3), cube(3) == 3 * 3 * 3
    (27, True)
    >>> cache_info()["example.cube"] == {"size": 1, "maxsize": 8, "hits": 1, "misses": 1}
    True
    """

    def deco(fn):
        cached = functools.lru_cache(maxsize=maxsize)(fn)
        _LruStore(name, cached)
        return cached

    return deco


def clear_cache():
    """Empty every store of this module (tables and interpolants are rebuilt on their next use).

    >>> from vep_exact.cache import clear_cache, cache_info
    >>> clear_cache()
    >>> all(v["size"] == 0 for v in cache_info().values())
    True
    """
    for store in list(_STORES.values()):
        store.clear()


def cache_info():
    """{store name: {"size", "maxsize", "hits", "misses"}} of the stores created so far.

    Examples
    --------
    >>> store = BoundedStore("example.info", 4)
    >>> store.get("a", lambda: 1), store.get("a", lambda: 2)      # the second is a hit: 1, not rebuilt
    (1, 1)
    >>> cache_info()["example.info"]
    {'size': 1, 'maxsize': 4, 'hits': 1, 'misses': 1}
    """
    return {name: store.info() for name, store in sorted(_STORES.items())}
