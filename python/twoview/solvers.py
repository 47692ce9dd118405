"""Minimal solvers on bearing vectors and normalized points (twoview._twoview.solvers).

`names()` lists the registered essential-matrix solvers; `five_point(f0, f1, solver=...)`
runs any of them; `seven_point`, `eight_point`, `essential_eight_point`, `homography`,
`rotation` and `pose_from_essential` are the library's small solvers.
"""
from . import _twoview

globals().update({k: v for k, v in vars(_twoview.solvers).items() if not k.startswith("__")})
__all__ = [k for k in vars(_twoview.solvers) if not k.startswith("_")]
