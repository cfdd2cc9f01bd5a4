"""optri: optimal (maximum-likelihood) triangulation from two, three or N views.

A numpy API over the optri C core (Sugaya, Niitsuma & Kanatani, "Optimal
Triangulation from Three Views"):

- ``triangulatePoints(P1, P2, pts1, pts2)`` and ``correctMatches(F, pts1, pts2)``
  take the arguments of their cv2 namesakes and return the same shapes and
  dtypes, with the optimal answers: swap ``cv2.`` for ``optri.``.
- ``triangulate(Ps, points, method="optimal", f0=600.0, covariance=False,
  sigma=None)`` takes V cameras and V (N, 2) point arrays (a NaN pair marks a
  view a point lacks) and returns a ``TriangulationResult`` with the 3-D points,
  the reprojection errors, a ``Status`` per point, the iteration counts, the
  corrected image points, the views used and, if asked, each point's
  covariance.
- ``python -m optri.experiments`` reruns the paper's section-10 experiments.

Batches run in C with the GIL released; nothing loops over points in Python.
"""

from . import _core
from ._cv2 import correctMatches, triangulatePoints
from ._status import Status
from ._triangulate import TriangulationResult, method_max_views, triangulate

#: Most cameras a rig can hold (OPTRI_MAX_VIEWS).
MAX_VIEWS = _core.MAX_VIEWS
#: The paper's scale constant, about the image size in pixels (OPTRI_DEFAULT_F0).
DEFAULT_F0 = _core.DEFAULT_F0
#: The range of a given sigma, pixels (OPTRI_SIGMA_MIN, OPTRI_SIGMA_MAX); 0 or
#: None estimates it from each point's residual.
SIGMA_MIN = _core.SIGMA_MIN
SIGMA_MAX = _core.SIGMA_MAX

__version__ = "%d.%d.%d" % _core.VERSION

__all__ = [
    "DEFAULT_F0",
    "MAX_VIEWS",
    "SIGMA_MAX",
    "SIGMA_MIN",
    "Status",
    "TriangulationResult",
    "correctMatches",
    "method_max_views",
    "triangulate",
    "triangulatePoints",
]
