"""vsu: flexure variable-stiffness units, from geometry to joint stiffness.

The public API (:data:`__all__`, also what ``dir(vsu)`` and tab completion list) is imported lazily so that
``import vsu`` stays cheap (no matplotlib, trimesh or manifold3d at import time). ``vsu.joint`` and
``vsu.calibrate`` are modules (they re-export :mod:`vsu.analysis.joint` and
:mod:`vsu.analysis.studies.calibrate`),
reachable as attributes without an import, as are ``vsu.design``, ``vsu.analysis``, ``vsu.report`` and
``vsu.units``.
"""

from __future__ import annotations

import importlib
import os

# One BLAS/OpenMP thread unless the user asks for more: the solvers factor small banded systems, where a
# threaded BLAS only spins its threads on a shared machine (vsu report: 0.2-0.3 s less CPU). Set before
# numpy is first imported, which reads them once.
for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS"):
    os.environ.setdefault(_name, "1")
del _name

__version__ = "0.1.0"

_LAZY = {
    # design
    "load_design": "vsu.design.schema",
    "as_design": "vsu.design.resolve",
    "Design": "vsu.design.model",
    "Material": "vsu.design.model",
    "RhombusGeometry": "vsu.design.model",
    # characterisation and fit
    "characterise": "vsu.analysis.flexure.characterise",
    "CharacterisationResult": "vsu.analysis.flexure.characterise",
    "fit_quadratic": "vsu.analysis.flexure.fit",
    # laws
    "QuadraticLaw": "vsu.analysis.flexure.law",
    "paper_law": "vsu.analysis.flexure.law",
    "load_material": "vsu.design.schema",
    # comparison and the report
    "compare": "vsu.analysis.studies.compare",
    "run_study": "vsu.analysis.studies.study",
    "build_report": "vsu.report.writer",
    "to_dict": "vsu.report.serialise",
    # joint
    "JointGeometry": "vsu.analysis.joint",
    "load_joint": "vsu.analysis.joint",
}
#: subpackages and modules reachable as attributes
_MODULES = ("joint", "calibrate", "design", "analysis", "report", "units")

__all__ = ["__version__", *_LAZY, *_MODULES]


def __getattr__(name: str):
    if name in _MODULES:
        value = importlib.import_module(f"vsu.{name}")
    elif name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name]), name)
    else:
        raise AttributeError(f"module 'vsu' has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    """The public API (and the module's dunders), for ``dir(vsu)`` and tab completion."""
    return sorted({*__all__, *(n for n in globals() if n.startswith("__"))})
