"""Which members a class page of the reference documents.

:class:`vep_exact.context.Float64Context` holds numpy's functions as attributes
(``exp = staticmethod(np.exp)``, ...); they are numpy's, documented by numpy, and
autodoc cannot read a signature from a ufunc.  A member that is a numpy ufunc or a
builtin function is left out of the class pages.
"""

from __future__ import annotations

import types


def _skip(app, what, name, obj, skip, options):
    import numpy as np

    if what == "class" and isinstance(obj, (np.ufunc, types.BuiltinFunctionType)):
        return True
    return None


def setup(app):
    app.connect("autodoc-skip-member", _skip)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
