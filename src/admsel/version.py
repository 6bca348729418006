"""The package version and the versions a report records (a leaf: imports nothing from admsel)."""

from __future__ import annotations

import platform

__version__ = "0.1.0"


def versions() -> dict[str, str]:
    """``versions`` of every report: admsel, casadi, numpy and python (machine-dependent, like ``timing``)."""
    import casadi
    import numpy

    return {"admsel": __version__, "casadi": casadi.__version__, "numpy": numpy.__version__,
            "python": platform.python_version()}
