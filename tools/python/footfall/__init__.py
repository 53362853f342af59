"""Footfall from Python: read mocap clips as numpy arrays, retarget them onto other bodies
(lower-limb-vector retargeting, Qu et al. 2012), measure the result, and run whole
libraries through the pipeline. docs/python.md shows each at work.

Every array is in metres with Y up; rotations are unit quaternions in (x, y, z, w) order.
Problems with input raise footfall.Error, whose str() is the compiler-style
``path:line:column: error: message [code]`` line.
"""

from ._footfall import (
    GROUND_MATCHES,
    METHODS,
    PRESETS,
    SEGMENTS,
    Clip,
    Result,
    __version__,
    humanml3d,
    humanml3d_offsets,
    humanml3d_stats,
    measure,
    read,
    retarget,
    run,
    sample_targets,
)
from .errors import Error, FileError, RunError

__all__ = [
    "Clip",
    "Error",
    "FileError",
    "GROUND_MATCHES",
    "METHODS",
    "PRESETS",
    "Result",
    "RunError",
    "SEGMENTS",
    "__version__",
    "humanml3d",
    "humanml3d_offsets",
    "humanml3d_stats",
    "measure",
    "read",
    "retarget",
    "run",
    "sample_targets",
]
