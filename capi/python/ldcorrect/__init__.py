"""Automatic radial lens distortion correction from one photograph.

Python bindings of ld's flat C API (``libld_c.so``) through ctypes: the one-parameter division
model of Aleman-Flores, Alvarez, Gomez and Santana-Cedres, IPOL 2014, estimated from the
distorted straight lines of the image by an improved Hough transform, and the corrected image.

Images are numpy arrays: ``(H, W)`` gray, or ``(H, W, C)`` with C = 1, 3 (BGR) or 4 (BGRA), of
dtype uint8, uint16 or float32. An array whose rows are contiguous (any row stride, e.g. a crop)
is passed to the library without a copy; other layouts are copied first.

    >>> import ldcorrect
    >>> img = ldcorrect.read_pnm("photo.pgm")
    >>> result = ldcorrect.estimate(img)
    >>> result.model.p, result.report.num_lines
    >>> fixed = ldcorrect.undistort(img, result.model)

Every failure raises an :class:`LdError` subclass carrying the C status and the library's message,
which names the offending argument. The GIL is released during every call into the library, so
threads estimate in parallel.
"""
from __future__ import annotations

# The package is a module per job; every public name is re-exported here, so that the whole API is
# ``ldcorrect.<name>``: _loader (the library, its version), _errors (statuses as exceptions),
# _params (the parameters), _model (the model and the points it maps), _images (arrays as the
# library's images), _estimate (estimates and their results), _exports (OpenCV's camera models),
# _undistort (corrected images) and pnm.
from . import _capi
from ._errors import (BadSizeError, BufferTooSmallError, InternalError, InvalidArgumentError, LdError, NoLinesError,
                      NotImplementedInBuildError, NullArgumentError, OutOfMemoryError, OutOfRangeError, Status,
                      StructSizeError, UnsupportedFormatError)
from ._estimate import JointResult, Line, Report, Result, estimate, estimate_joint
from ._exports import OpenCVCamera, export_opencv, save_opencv_export
from ._loader import library_path, version, version_info
from ._model import Model, distort_points, undistort_points
from ._params import (MODEL_K1, MODEL_K1_CENTER, MODEL_K1K2_CENTER, MODEL_K1K2, REFINE_BOTH, REFINE_CERES, REFINE_NEWTON,
                      ModelKind, ParamInfo, Params, RefineMethod, param_info)
from ._undistort import Undistorter, undistort
from .pnm import read_pnm, write_pnm

__all__ = [
    "Status", "LdError", "NullArgumentError", "InvalidArgumentError", "OutOfRangeError", "BadSizeError",
    "UnsupportedFormatError", "NoLinesError", "NotImplementedInBuildError", "StructSizeError",
    "BufferTooSmallError", "OutOfMemoryError", "InternalError",
    "RefineMethod", "ModelKind", "Params", "ParamInfo", "param_info", "Model", "Report", "Line", "Result",
    "JointResult", "Undistorter",
    "OpenCVCamera", "estimate", "estimate_joint", "undistort", "undistort_points", "distort_points",
    "export_opencv", "save_opencv_export", "version", "version_info", "library_path",
    "read_pnm", "write_pnm", "REFINE_NEWTON", "REFINE_CERES", "REFINE_BOTH",
    "MODEL_K1", "MODEL_K1_CENTER", "MODEL_K1K2_CENTER", "MODEL_K1K2",
]

# The public classes and functions say they are ldcorrect's, as when they were defined here: their
# repr, tracebacks and pickles name ldcorrect.<name>, whichever module defines them.
for _name in __all__:
    _obj = globals()[_name]
    if isinstance(_obj, type) or callable(_obj) and hasattr(_obj, "__code__"):
        _obj.__module__ = __name__
del _name, _obj
