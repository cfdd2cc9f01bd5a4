"""The two scenes of the paper's section 10, with the camera geometry stated.

The paper gives no numbers for its camera placement, so these are ours.  Both
scenes use 1000 x 1000 pixel images and f = 600 px with the principal point at
the image centre: K = [[600, 0, 500], [0, 600, 500], [0, 0, 1]].  Cameras look
at a target point with image x to the right and y down (world -y is up).
Lengths are in arbitrary world units.

planar  11 x 11 grid on the plane z = 0, spacing 0.44 (x, y in [-2.2, 2.2]).
        Three cameras with collinear centres (-2, -2.5, 3.5), (0, -2.5, 3.5)
        and (2, -2.5, 3.5), on a line parallel to the grid's x axis, all
        looking at the grid centre (0, 0, 0): 2 units between neighbours at
        a distance of 4.3 to 4.7, the plane seen obliquely (the middle camera
        35.5 degrees from its normal).  The grid stays within x 63..937,
        y 145..795 pixels in all three images.
curved  11 x 11 grid on a cylinder of radius 2 (axis x = 0, z = -2), bulging
        towards the cameras: (2 sin t, y, 2 cos t - 2) for t in [-35, 35]
        degrees and y in [-1.2, 1.2].  Three cameras surround it, 5 units
        from the cylinder axis at azimuths -30, 0 and +30 degrees and heights
        -0.6, +0.9 and -0.6 (centres (-2.5, -0.6, 2.33), (0, 0.9, 3),
        (2.5, -0.6, 2.33)), all looking at (0, 0, -0.6), 3.7 to 3.9 units
        away.  Every grid point faces every camera (the largest angle between
        a surface normal and a line of sight is 89 degrees); the grid stays
        within x 284..716, y 270..752 pixels.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

IMAGE_SIZE = (1000, 1000)
FOCAL_PX = 600.0
K = np.array([[FOCAL_PX, 0.0, 500.0], [0.0, FOCAL_PX, 500.0], [0.0, 0.0, 1.0]])


@dataclass(frozen=True)
class Scene:
    """A grid of 3-D points and the cameras that see it."""

    name: str
    title: str
    X: np.ndarray        # (N, 3) true 3-D points
    Ps: np.ndarray       # (V, 3, 4) pixel projection matrices
    centres: np.ndarray  # (V, 3) camera centres

    def project(self) -> np.ndarray:
        """(V, N, 2): the noise-free image points."""
        return np.stack([project(P, self.X) for P in self.Ps])


def project(P: np.ndarray, X: np.ndarray) -> np.ndarray:
    """Pixel projections (N, 2) of the points X (N, 3) through P (3, 4)."""
    x = X @ P[:, :3].T + P[:, 3]
    return x[:, :2] / x[:, 2:3]


def look_at(centre, target) -> np.ndarray:
    """P = K [R | -R C] for a camera at `centre` looking at `target`, with
    image x to the right and image y down when world -y is up."""
    C = np.asarray(centre, dtype=float)
    z = np.asarray(target, dtype=float) - C
    z /= np.linalg.norm(z)
    x = np.cross(z, (0.0, -1.0, 0.0))
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    R = np.stack([x, y, z])
    return K @ np.hstack([R, -(R @ C)[:, None]])


def planar() -> Scene:
    u, v = np.meshgrid(np.linspace(-2.2, 2.2, 11), np.linspace(-2.2, 2.2, 11))
    X = np.stack([u.ravel(), v.ravel(), np.zeros(u.size)], axis=1)
    centres = np.array([(-2.0, -2.5, 3.5), (0.0, -2.5, 3.5), (2.0, -2.5, 3.5)])
    Ps = np.stack([look_at(c, (0.0, 0.0, 0.0)) for c in centres])
    return Scene("planar", "planar grid, collinear cameras", X, Ps, centres)


def curved() -> Scene:
    radius = 2.0
    t, v = np.meshgrid(np.radians(np.linspace(-35.0, 35.0, 11)), np.linspace(-1.2, 1.2, 11))
    t, v = t.ravel(), v.ravel()
    X = np.stack([radius * np.sin(t), v, radius * np.cos(t) - radius], axis=1)
    dist = 5.0
    centres = np.array(
        [
            (dist * np.sin(np.radians(az)), h, dist * np.cos(np.radians(az)) - radius)
            for az, h in ((-30.0, -0.6), (0.0, 0.9), (30.0, -0.6))
        ]
    )
    Ps = np.stack([look_at(c, (0.0, 0.0, -0.6)) for c in centres])
    return Scene("curved", "curved grid, surrounding cameras", X, Ps, centres)


SCENES = {"planar": planar, "curved": curved}
