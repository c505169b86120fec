"""Every public function and class of the API reference has a runnable example in its docstring.

The API pages (docs/_ext/api_pages.py, ``GROUPS``) document each name of the ``__all__`` of their
modules on a page of its own (the pages in ``DOCSTRING_ONLY`` show their modules' docstrings alone);
each of those docstrings carries a doctest (``>>>``), run by ``pytest --doctest-modules``.
"""

from __future__ import annotations

import importlib
import importlib.util
import inspect
from pathlib import Path

import pytest

_API_PAGES = Path(__file__).resolve().parent.parent / "docs" / "_ext" / "api_pages.py"


def _api_pages():
    spec = importlib.util.spec_from_file_location("_vep_api_pages", _API_PAGES)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


_PAGES = _api_pages()
MODULES = [m for page, _, _, modules in _PAGES.GROUPS if page not in _PAGES.DOCSTRING_ONLY for m in modules]

#: to get examples: the public names of the LAOS under imposed stress and of the certified moduli
#: (temporary; remove a name here when its docstring has its example)
PENDING = {
    # to get an example: its one call builds every section of the document (about 30 s from a cold start)
    "derivation_doc": {"document_equations"},
}


def _has_example(obj):
    """The object's own docstring holds a doctest (a class does not inherit its base's)."""
    return ">>>" in (obj.__doc__ or "")


def _public(modname):
    mod = importlib.import_module(f"vep_exact.{modname}")
    for name in getattr(mod, "__all__", []):
        obj = getattr(mod, name)
        if inspect.isclass(obj) or callable(obj):
            yield name, obj


def test_the_pages_list_modules():
    assert len(MODULES) > 20 and "precision" in MODULES and "parallel" in MODULES
    assert set(PENDING) <= set(MODULES)


@pytest.mark.parametrize("modname", MODULES)
def test_every_public_name_has_an_example(modname):
    names = dict(_public(modname))
    pending = PENDING.get(modname, set())
    assert pending <= set(names), f"vep_exact.{modname}: no such public names {sorted(pending - set(names))}"
    missing = [n for n, obj in names.items() if n not in pending and not _has_example(obj)]
    assert not missing, f"vep_exact.{modname}: docstrings without an example (>>>): {missing}"


def test_the_check_sees_a_missing_example():
    def undocumented():
        """A docstring without an example."""

    def documented():
        """A docstring with one.

        >>> 1 + 1
        2
        """

    class Documented:
        """A class with one.

        >>> Documented.__name__
        'Documented'
        """

    class Subclass(Documented):
        pass

    assert not _has_example(undocumented) and _has_example(documented)
    assert _has_example(Documented) and not _has_example(Subclass)
