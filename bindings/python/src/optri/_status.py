"""The status codes of the C core, as a Python IntEnum (mirror of optri/status.h)."""

from __future__ import annotations

import enum

from . import _core


class Status(enum.IntEnum):
    """Outcome of one point, as the core reports it (``optri/status.h``).

    0 is success.  Negative codes are caller errors: the point's outputs are
    NaN.  Positive codes are numerical outcomes: the outputs hold the best
    answer found, and the code says why it deserves less trust than ``OK``.
    Members compare equal to the plain integers stored in
    ``TriangulationResult.status``, so ``res.status == Status.OK`` works on
    the whole array.
    """

    OK = 0
    ERR_NULL = -1          #: a required argument was missing
    ERR_SIZE = -2          #: a count or size was out of range
    ERR_NONFINITE = -3     #: the point holds NaN or Inf
    ERR_CAMERA = -4        #: a projection matrix is zero or rank-deficient
    ERR_OPTION = -5        #: an option was out of range
    ERR_UNSUPPORTED = -6   #: a valid request this version cannot serve yet
    NOT_CONVERGED = 1      #: iteration cap or oscillation; best point found
    BEHIND_CAMERA = 2      #: in front of some cameras and behind others
    DEGENERATE = 3         #: parallel rays, coincident centres, point at infinity
    VIEWS_LEFT_OUT = 4     #: the outlier rule left out the views of ``rejected``
    NO_INLIERS = 5         #: no set of two or more views passes the outlier rule
    SMALL_ANGLE = 6        #: only with min_angle: ok, but the rays meet below it

    @property
    def description(self) -> str:
        """The core's short name for this code (``optri_status_str``)."""
        return _core.status_str(int(self))

    @property
    def is_error(self) -> bool:
        """True for caller errors (negative codes): the outputs are NaN."""
        return self < 0
