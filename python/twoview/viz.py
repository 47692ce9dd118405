"""Pictures as 8-bit BGR arrays (twoview._twoview.viz), ready for cv2.imwrite.

`flow_to_color(flow)` is the flow picture of `twoview flow` (colour wheel legend),
`depth_to_color(depth)` the depth.png of `twoview depth` (scale bar), `plot_matches(image0,
image1, result)` the two images side by side with inliers green and outliers red.
"""
from . import _twoview

globals().update({k: v for k, v in vars(_twoview.viz).items() if not k.startswith("__")})
__all__ = [k for k in vars(_twoview.viz) if not k.startswith("_")]
