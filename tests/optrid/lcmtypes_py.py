"""The optri LCM types (lcm-gen's Python output) next to the optri package.

lcm-gen writes the types of LCM package `optri` as a Python package named
`optri` too (build/lcmtypes/python/optri/), which is also the name of the
optri Python bindings.  Both are wanted here: the bindings are the oracle,
the types are the messages.  So the generated modules are added to the
bindings' package (its __path__), and each class is bound on the package as
lcm-gen's own __init__.py would do, so that `optri.camera_t` inside
rig_calibration_t.py finds the class.

    import lcmtypes_py
    T = lcmtypes_py.load("build/lcmtypes/python")
    msg = T.keypoint_triplets_t()
"""

import importlib
import os
import types

TYPES = ("camera_t", "keypoint_triplets_t", "points3d_t", "rig_calibration_t", "daemon_status_t",
         "keypoint_tracks_t", "track_points_t")


def load(python_dir):
    """Import the generated types from python_dir (holding optri/*.py)."""
    import optri  # the bindings: must be importable first

    pkg_dir = os.path.join(os.path.abspath(python_dir), "optri")
    if not os.path.isfile(os.path.join(pkg_dir, "keypoint_triplets_t.py")):
        raise FileNotFoundError(f"no generated LCM types in {pkg_dir} (build the project first)")
    if pkg_dir not in optri.__path__:
        optri.__path__.append(pkg_dir)
    ns = types.SimpleNamespace()
    # camera_t first: rig_calibration_t refers to it at decode time.
    for name in TYPES:
        cls = getattr(importlib.import_module(f"optri.{name}"), name)
        setattr(optri, name, cls)
        setattr(ns, name, cls)
    return ns
