"""twoview: two-view structure from motion.

Camera motion and depth from two images through the classic pipeline (dense matching, a mask
of reliable matches, LO-RANSAC five-point, refinement, plane sweep), with numpy arrays in and
out. Poses are named by direction: cam1_from_cam0 maps camera-0 points to camera 1,
X1 = R X0 + t. Keyword options come from the library's options tables (`options(name)`);
matchers, masks, solvers, depth methods and datasets from its registries (`matchers()`,
`masks()`, `solvers.names()`, `depth_methods()`, `datasets()`). See docs/python.md.
"""
from . import _twoview
from ._twoview import *  # noqa: F401,F403
from . import solvers  # noqa: F401
from . import viz  # noqa: F401

__all__ = [name for name in dir(_twoview) if not name.startswith("_")]
__version__ = "0.1.0"
