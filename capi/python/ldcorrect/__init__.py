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

import ctypes
import difflib
import enum
import os
import threading
from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _capi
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
    "MODEL_K1", "MODEL_K1_CENTER", "MODEL_K1K2_CENTER",
]


class _NamedEnum(enum.IntEnum):
    """An ld.h enumeration whose members are also given by name: "ceres", "k1-center" (any case,
    "-" or "_"), as ld_correct's options spell them."""

    @property
    def label(self) -> str:
        return self.name.lower().replace("_", "-")

    @classmethod
    def coerce(cls, value: Any, what: str) -> Union["_NamedEnum", int]:
        if isinstance(value, cls):
            return value
        if isinstance(value, str):
            key = value.strip().upper().replace("-", "_")
            if key in cls.__members__:
                return cls[key]
            raise ValueError("%s must be one of %s (or its number), got %r"
                             % (what, ", ".join(repr(m.label) for m in cls), value))
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
            raise TypeError("%s must be one of %s or an int, got %s"
                            % (what, ", ".join(repr(m.label) for m in cls), type(value).__name__))
        try:
            return cls(int(value))
        except ValueError:
            return int(value)  # the library names the value out of range


class RefineMethod(_NamedEnum):
    """ld_refine_method: "newton", "ceres" or "both"."""
    NEWTON = 0
    CERES = 1
    BOTH = 2


class ModelKind(_NamedEnum):
    """ld_model_kind: "k1", "k1-center" or "k1k2-center"."""
    K1 = 0
    K1_CENTER = 1
    K1K2_CENTER = 2


REFINE_NEWTON, REFINE_CERES, REFINE_BOTH = RefineMethod.NEWTON, RefineMethod.CERES, RefineMethod.BOTH
MODEL_K1, MODEL_K1_CENTER, MODEL_K1K2_CENTER = ModelKind.K1, ModelKind.K1_CENTER, ModelKind.K1K2_CENTER

_INTERPOLATIONS = {"nearest": 0, "linear": 1, "cubic": 2, "lanczos4": 4}
_DEPTHS = {np.dtype(np.uint8): 0, np.dtype(np.uint16): 1, np.dtype(np.float32): 2}

_lib_lock = threading.Lock()
_lib: Optional[ctypes.CDLL] = None


def _library() -> ctypes.CDLL:
    global _lib
    if _lib is None:
        with _lib_lock:
            if _lib is None:
                _lib = _capi.load()
    return _lib


def library_path() -> str:
    """The file the C library was loaded from (LD_C_LIBRARY, LD_LIBRARY_PATH, the copy bundled in
    the package, or the system's)."""
    return getattr(_library(), "_ldcorrect_path", "")


# ---- errors ----------------------------------------------------------------------------------

class Status(enum.IntEnum):
    """The ld_status codes of ld.h."""
    OK = 0
    NULL_ARGUMENT = 1
    INVALID_ARGUMENT = 2
    OUT_OF_RANGE = 3
    BAD_SIZE = 4
    UNSUPPORTED_FORMAT = 5
    NO_LINES = 6
    NOT_IMPLEMENTED = 7
    STRUCT_SIZE = 8
    BUFFER_TOO_SMALL = 9
    OUT_OF_MEMORY = 10
    INTERNAL = 11


class LdError(Exception):
    """A failed call into ld. ``status`` is the C status, ``message`` the library's detail."""

    status: Union[Status, int] = Status.INTERNAL

    def __init__(self, status: Union[Status, int], message: str) -> None:
        try:
            status = Status(status)
        except ValueError:
            pass
        self.status = status
        self.message = message
        name = status.name if isinstance(status, Status) else "status %d" % status
        super().__init__("%s: %s" % (name, message) if message else name)


class NullArgumentError(LdError):
    """A required argument was missing."""


class InvalidArgumentError(LdError, ValueError):
    """A value is NaN or infinite, inconsistent, or otherwise invalid."""


class OutOfRangeError(LdError, ValueError):
    """A value is outside its domain (a parameter, p, an index)."""


class BadSizeError(LdError, ValueError):
    """An image size or stride is impossible, too small for the method, or does not match."""


class UnsupportedFormatError(LdError, TypeError):
    """Channels or sample type that ld does not handle."""


class NoLinesError(LdError):
    """The image holds no usable straight line: there is nothing to estimate the distortion from."""


class NotImplementedInBuildError(LdError, NotImplementedError):
    """A feature missing from this build of the library (e.g. the Ceres refinement)."""


class StructSizeError(LdError):
    """These bindings and the library disagree on a structure: a version mismatch."""


class BufferTooSmallError(LdError, ValueError):
    """An output buffer is smaller than needed."""


class OutOfMemoryError(LdError, MemoryError):
    """The library could not allocate memory."""


class InternalError(LdError):
    """Any other failure inside the library."""


_ERRORS = {
    Status.NULL_ARGUMENT: NullArgumentError,
    Status.INVALID_ARGUMENT: InvalidArgumentError,
    Status.OUT_OF_RANGE: OutOfRangeError,
    Status.BAD_SIZE: BadSizeError,
    Status.UNSUPPORTED_FORMAT: UnsupportedFormatError,
    Status.NO_LINES: NoLinesError,
    Status.NOT_IMPLEMENTED: NotImplementedInBuildError,
    Status.STRUCT_SIZE: StructSizeError,
    Status.BUFFER_TOO_SMALL: BufferTooSmallError,
    Status.OUT_OF_MEMORY: OutOfMemoryError,
    Status.INTERNAL: InternalError,
}


def _check(status: int) -> None:
    if status != 0:
        # The message is thread-local in the library and ctypes calls run on this thread, so it
        # belongs to the call that just failed.
        raw = _library().ld_last_error_message()
        message = raw.decode("utf-8", "replace") if raw else ""
        raise _ERRORS.get(status, LdError)(status, message)


# ---- version ---------------------------------------------------------------------------------

def version_info() -> Tuple[int, int, int]:
    """The (major, minor, patch) version of the loaded library."""
    v = _library().ld_version()
    return (v // 10000, v // 100 % 100, v % 100)


def version() -> str:
    """The version of the loaded library, e.g. "0.1.0"."""
    return "%d.%d.%d" % version_info()


# ---- parameters ------------------------------------------------------------------------------

_PARAM_NAMES = tuple(name for name, _ in _capi.Params._fields_ if name != "struct_size")


class Params:
    """Every estimation parameter, with the paper's defaults (taken from the library).

    Names are those of ld.h's ld_params; :func:`param_info` describes each (stage, type, default,
    range, ld_correct option, help). Angles are in degrees, distances in pixels. The library
    validates them when it estimates.

    >>> Params(p_max=2.0, max_lines=20)
    """

    canny_sigma: float
    canny_low: float
    canny_high: float
    max_distance: float
    max_angle: float
    max_lines: int
    angle_step: float
    distance_step: float
    p_min: float
    p_max: float
    p_step: float
    min_length: int
    min_angle_sep: float
    min_distance_sep: float
    fast_search: bool
    refine_method: RefineMethod
    model: ModelKind
    newton_step: float
    newton_tolerance: float
    max_iterations: int
    cross_check_tolerance: float
    subpixel_edges: bool
    refine_tolerance: float

    def __init__(self, **overrides: Any) -> None:
        c = _capi.new(_capi.Params)
        _check(_library().ld_params_init(ctypes.byref(c)))
        for name in _PARAM_NAMES:
            setattr(self, name, getattr(c, name))
        for name, value in overrides.items():
            setattr(self, name, value)

    def __setattr__(self, name: str, value: Any) -> None:
        if name not in _PARAM_NAMES:
            raise AttributeError("ldcorrect.Params has no parameter %r%s (known: %s)"
                                 % (name, _did_you_mean(name), ", ".join(_PARAM_NAMES)))
        object.__setattr__(self, name, _coerce_param(name, value))

    def as_dict(self) -> Dict[str, Any]:
        return {name: getattr(self, name) for name in _PARAM_NAMES}

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Params) and self.as_dict() == other.as_dict()

    def __repr__(self) -> str:
        return "Params(%s)" % ", ".join("%s=%r" % kv for kv in self.as_dict().items())

    def _to_c(self) -> _capi.Params:
        c = _capi.new(_capi.Params)
        for name in _PARAM_NAMES:
            setattr(c, name, _coerce_param(name, getattr(self, name)))
        return c


_PARAM_KINDS = dict(_capi.Params._fields_)
_PARAM_ENUMS = {"refine_method": RefineMethod, "model": ModelKind}
_PARAM_BOOLS = ("fast_search", "subpixel_edges")


@dataclass(frozen=True)
class ParamInfo:
    """One field of ld_params as the library's table of parameters describes it (ld_param_info)."""

    name: str              #: the field of ld_params and of :class:`Params`, e.g. "canny_sigma"
    cli_flag: str          #: ld_correct's option without "--"; for a bool, the switch that turns it off
    cxx_name: str          #: the field of cv::ld::EstimationParams (and its cv::FileStorage key)
    offset: int            #: offsetof(ld_params, name)
    type: str              #: "double", "int", "bool" or "enum"
    stage: str             #: "edges", "hough" or "refinement"
    default: float
    min: float             #: valid range (+-inf: unbounded); rules between parameters come on top
    max: float
    min_exclusive: bool
    max_exclusive: bool
    choices: Tuple[str, ...]  #: an enum's value names, for 0, 1, ...
    help: str


_PARAM_TYPES = ("double", "int", "bool", "enum")
_PARAM_STAGES = ("edges", "hough", "refinement")
_param_info: Optional[Tuple[ParamInfo, ...]] = None


def param_info() -> Tuple[ParamInfo, ...]:
    """Every estimation parameter the loaded library knows (ld_param_count / ld_param_describe),
    in the order of its table."""
    global _param_info
    if _param_info is None:
        lib = _library()
        out = []
        for i in range(lib.ld_param_count()):
            c = _capi.new(_capi.ParamInfo)
            _check(lib.ld_param_describe(i, ctypes.byref(c)))
            out.append(ParamInfo(
                name=c.name.decode(), cli_flag=c.cli_flag.decode(), cxx_name=c.cxx_name.decode(), offset=c.offset,
                type=_PARAM_TYPES[c.type] if 0 <= c.type < len(_PARAM_TYPES) else str(c.type),
                stage=_PARAM_STAGES[c.stage] if 0 <= c.stage < len(_PARAM_STAGES) else str(c.stage),
                default=c.default_value, min=c.min_value, max=c.max_value,
                min_exclusive=bool(c.min_exclusive), max_exclusive=bool(c.max_exclusive),
                choices=tuple(c.choices.decode().split("|")) if c.choices else (), help=c.help.decode()))
        _param_info = tuple(out)
    return _param_info


def _did_you_mean(name: str) -> str:
    close = difflib.get_close_matches(name, _PARAM_NAMES, n=1)
    return " (did you mean %r?)" % close[0] if close else ""


def _coerce_param(name: str, value: Any) -> Any:
    """A parameter's value as ld_params holds it, or a TypeError / ValueError naming it."""
    if name in _PARAM_ENUMS:
        return _PARAM_ENUMS[name].coerce(value, "parameter %s" % name)
    if name in _PARAM_BOOLS:
        if isinstance(value, (bool, np.bool_)) or (isinstance(value, (int, np.integer)) and value in (0, 1)):
            return bool(value)
        raise TypeError("parameter %s must be True or False, got %r" % (name, value))
    if isinstance(value, (str, bytes)) or not isinstance(value, (int, float, np.integer, np.floating)) \
            or isinstance(value, (bool, np.bool_)):
        raise TypeError("parameter %s must be a number, got %s %r" % (name, type(value).__name__, value))
    if _PARAM_KINDS[name] is ctypes.c_int:
        if isinstance(value, (float, np.floating)) and not float(value).is_integer():
            raise TypeError("parameter %s must be an integer, got %r" % (name, value))
        if not -2 ** 31 <= value < 2 ** 31:
            raise ValueError("parameter %s is out of the range of a C int: %r" % (name, value))
        return int(value)
    return float(value)


# ---- the model -------------------------------------------------------------------------------

@dataclass(frozen=True)
class Model:
    """A division model: x_corrected = c + (x - c) / (1 + k1 r^2 + k2 r^4), r = |x - c|.

    ``p`` is the normalised parameter for the image the model was made for (informative only: the
    library never reads it back)."""

    k1: float
    k2: float
    cx: float
    cy: float
    p: float = float("nan")

    @staticmethod
    def from_p(p: float, width: int, height: int) -> "Model":
        """The one-parameter model of normalised parameter p (> -0.5) for a width x height image,
        centred on the image centre."""
        m = _capi.new(_capi.Model)
        _check(_library().ld_model_from_p(float(p), int(width), int(height), ctypes.byref(m)))
        return Model._from_c(m)

    @staticmethod
    def _from_c(m: _capi.Model) -> "Model":
        return Model(k1=m.k1, k2=m.k2, cx=m.cx, cy=m.cy, p=m.p)

    def _to_c(self) -> _capi.Model:
        m = _capi.new(_capi.Model)
        m.k1, m.k2, m.cx, m.cy = float(self.k1), float(self.k2), float(self.cx), float(self.cy)
        m.p = float(self.p)
        return m

    def undistort_points(self, points: Any, out: Optional[np.ndarray] = None) -> np.ndarray:
        """Corrected positions of distorted points; see :func:`undistort_points`."""
        return undistort_points(self, points, out)

    def distort_points(self, points: Any, out: Optional[np.ndarray] = None) -> np.ndarray:
        """Distorted positions of corrected points; see :func:`distort_points`."""
        return distort_points(self, points, out)

    def save(self, path: Union[str, "os.PathLike[str]"], image_size: Optional[Tuple[int, int]] = None) -> None:
        """Writes the model as the C++ library does (``fs << "model" << model``, cv::FileStorage),
        in the format of the extension: .yml / .yaml, .json or .xml (each optionally .gz). With
        ``image_size`` = (width, height) it also writes image_width, image_height and p, as
        ``ld_correct --save-model`` does."""
        w, h = (0, 0) if image_size is None else _size_arg(image_size, "image_size")
        m = self._to_c()
        _check(_library().ld_model_save(ctypes.byref(m), w, h, _path_arg(path)))

    @staticmethod
    def load(path: Union[str, "os.PathLike[str]"], with_size: bool = False) -> Any:
        """Reads a model written by :meth:`save`, ``ld_correct --save-model`` or C++'s
        ``fs << "model" << model`` (YAML, JSON or XML). Its p is that of the stored image size (NaN
        when the file has none). With ``with_size``, returns ``(model, (width, height) or None)``.

        :raises FileNotFoundError: no such file.
        :raises InvalidArgumentError: not a model file (the message says why)."""
        encoded = _path_arg(path)
        if not os.path.exists(os.fsdecode(encoded)):
            raise FileNotFoundError(2, "no such model file", os.fsdecode(encoded))
        m = _capi.new(_capi.Model)
        w, h = ctypes.c_int(), ctypes.c_int()
        _check(_library().ld_model_load(encoded, ctypes.byref(m), ctypes.byref(w), ctypes.byref(h)))
        model = Model._from_c(m)
        if with_size:
            return model, ((w.value, h.value) if w.value > 0 else None)
        return model


def _path_arg(path: Any) -> bytes:
    if not isinstance(path, (str, bytes, os.PathLike)):
        raise TypeError("path must be a str or os.PathLike, got %s" % type(path).__name__)
    return os.fsencode(path)


def _size_arg(size: Any, name: str) -> Tuple[int, int]:
    try:
        w, h = size
    except (TypeError, ValueError):
        raise TypeError("%s must be a (width, height) pair, got %r" % (name, size)) from None
    for v in (w, h):
        if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, np.integer)):
            raise TypeError("%s must be a (width, height) pair of ints, got %r" % (name, size))
    return int(w), int(h)


def _model_arg(model: Any, name: str = "model") -> _capi.Model:
    if not isinstance(model, Model):
        raise TypeError("%s must be an ldcorrect.Model (e.g. estimate(img).model or Model.from_p(p, w, h)), got %s"
                        % (name, type(model).__name__))
    for field in ("k1", "k2", "cx", "cy"):
        v = getattr(model, field)
        if isinstance(v, (str, bytes)) or not isinstance(v, (int, float, np.integer, np.floating)):
            raise TypeError("%s.%s must be a number, got %r" % (name, field, v))
    return model._to_c()


# ---- images ----------------------------------------------------------------------------------

def _image_view(arr: np.ndarray, name: str, writable: bool) -> Tuple[_capi.Image, np.ndarray]:
    """An ld_image over arr's memory, and the array it points to (a copy when arr's layout is not
    one the library takes). Outputs are never copied: a wrong layout raises."""
    if not isinstance(arr, np.ndarray):
        if writable or arr is None or isinstance(arr, (str, bytes, int, float)):
            raise TypeError("%s must be a numpy array, got %s" % (name, type(arr).__name__))
        arr = np.asarray(arr)
    if not writable and not arr.dtype.isnative and arr.dtype.newbyteorder("=") in _DEPTHS:
        arr = arr.astype(arr.dtype.newbyteorder("="))  # byte-swapped samples: a native copy
    if arr.dtype not in _DEPTHS:
        raise UnsupportedFormatError(Status.UNSUPPORTED_FORMAT,
                                     "%s has dtype %s; ld takes uint8, uint16 or float32 (convert with .astype)"
                                     % (name, arr.dtype))
    if arr.ndim == 2:
        channels = 1
    elif arr.ndim == 3:
        channels = arr.shape[2]
    else:
        raise BadSizeError(Status.BAD_SIZE, "%s must have shape (H, W) or (H, W, C), got %s" % (name, arr.shape))
    if arr.ndim == 3 and channels not in (1, 3, 4):
        raise UnsupportedFormatError(Status.UNSUPPORTED_FORMAT,
                                     "%s->channels must be 1 (gray), 3 (BGR) or 4 (BGRA): %s has shape %s"
                                     % (name, name, arr.shape))
    item = arr.dtype.itemsize
    # The library walks rows by a positive byte stride with pixels and channels packed inside a row.
    packed = (arr.strides[1] == channels * item and (arr.ndim == 2 or arr.strides[2] == item)
              and arr.strides[0] >= arr.shape[1] * channels * item and arr.dtype.isnative
              and arr.ctypes.data % item == 0)
    if writable:
        if not arr.flags.writeable:
            raise ValueError("%s is read-only" % name)
        if not packed:
            raise ValueError("%s must have packed rows (e.g. np.empty((h, w, c), dtype)); got strides %s"
                             % (name, arr.strides))
    elif not packed:
        arr = np.array(arr, order="C", copy=True)  # a fresh array: packed, aligned, native
    v = _capi.new(_capi.Image)
    v.data = arr.ctypes.data
    v.width = arr.shape[1]
    v.height = arr.shape[0]
    v.stride = arr.strides[0] if arr.shape[0] > 1 else arr.shape[1] * channels * item
    v.channels = channels
    v.depth = _DEPTHS[arr.dtype]
    v.size = v.stride * (arr.shape[0] - 1) + arr.shape[1] * channels * item if arr.shape[0] > 0 else 0
    return v, arr


class _Borrowed:
    """Exposes memory owned by a library handle to numpy, keeping the handle (a _Handle) alive."""

    def __init__(self, owner: object, address: int, shape: Tuple[int, ...], typestr: str) -> None:
        self._owner = owner
        self.__array_interface__ = {"data": (address, True), "shape": shape, "typestr": typestr, "version": 3}


def _borrow(owner: object, address: Optional[int], shape: Tuple[int, ...], dtype: Any) -> np.ndarray:
    if not address or 0 in shape:
        a = np.empty(shape, dtype)
        a.flags.writeable = False
        return a
    return np.asarray(_Borrowed(owner, address, shape, np.dtype(dtype).str))


# ---- estimation ------------------------------------------------------------------------------

@dataclass(frozen=True)
class Report:
    """The figures of an estimate (ld_report)."""

    width: int
    height: int
    lines_found: bool
    r_max: float
    p0: float
    p: float
    k1: float
    cx: float
    cy: float
    error0: float
    error: float
    num_edge_points: int
    num_lines: int
    num_points: int
    iterations: int
    converged: bool
    time_edges_ms: float
    time_hough_ms: float
    time_association_ms: float
    time_refine_ms: float
    time_total_ms: float
    #: how far to trust the estimate (doc/confidence.md); the reasons are in Result.warnings
    refined_by: str           #: "newton" or "ceres": the solver that produced the model
    fitted_model: str         #: "k1", "k1-center" or "k1k2-center" (k1 after a fallback)
    p_std: float              #: standard deviation of p
    corner_px: float          #: what one p_std moves the farthest corner by, px
    reach: float              #: how far the lines reach, fraction of r_max
    line_agreement: float     #: 1: the lines agree as well as their noise allows
    line_spread_p: float      #: spread of the p each line alone prefers
    peak_prominence: float    #: relief of the Hough score curve
    p_searched_min: float
    p_searched_max: float
    at_range_end: bool
    reliable: bool
    center_std_x: float       #: standard deviation of the centre, px (extended models)
    center_std_y: float
    k2_std: float             #: standard deviation of k2 (k1k2-center)
    #: k1 r_max^2, defined for every lens; a circular fisheye (singular circle inside the frame,
    #: kappa <= -1) has no p: p and p_std are NaN
    kappa: float
    kappa_std: float
    image_circle_radius: float  #: a circular fisheye's image circle, px (0: none)
    search_radius: float      #: the radius p0 and the Hough curve's p are about

    @staticmethod
    def _from_c(r: _capi.Report) -> "Report":
        values = {name: getattr(r, name) for name, _ in _capi.Report._fields_ if name != "struct_size"}
        for flag in ("lines_found", "converged", "at_range_end", "reliable"):
            values[flag] = bool(values[flag])
        values["refined_by"] = {0: "newton", 1: "ceres"}.get(values["refined_by"], "newton")
        values["fitted_model"] = {0: "k1", 1: "k1-center", 2: "k1k2-center"}.get(values["fitted_model"], "k1")
        return Report(**values)

    @property
    def uncertainty(self) -> dict:
        """``{"p_std": ..., "corner_px": ...}``, as ld_correct --json writes it."""
        return {"p_std": self.p_std, "corner_px": self.corner_px}


@dataclass(frozen=True)
class Line:
    """A detected line: cos(angle) x + sin(angle) y + distance = 0 in corrected coordinates (angle
    in radians), its Hough votes, and its edge points in the distorted image: a read-only
    ``(n, 2)`` float32 array that views the result's memory (no copy)."""

    angle: float
    distance: float
    votes: float
    points: np.ndarray


class _Handle:
    """Owns one C handle (an ld_result or ld_joint_result) and releases it when the last Python
    object that needs it goes: the Result(s) and the arrays viewing the handle's memory hold a
    reference to this object, and it refers to nothing of theirs, so no reference cycle can keep a
    handle alive (numpy arrays do not take part in garbage collection through their ``base``)."""

    __slots__ = ("address", "_destroy", "__weakref__")

    def __init__(self, address: int, destroy: str) -> None:
        self.address = address
        self._destroy = destroy

    def __del__(self) -> None:
        address, self.address = getattr(self, "address", None), None
        if address and _lib is not None:
            getattr(_lib, self._destroy)(address)


class Result:
    """The outcome of :func:`estimate`: ``model``, ``report``, ``lines``, the Hough score curve
    (``p_values``, ``scores``) and ``warnings``. The arrays are read-only views of the library's
    result handle, which lives as long as any of them (or this object) does, and no longer."""

    def __init__(self, handle: _Handle, address: Optional[int] = None) -> None:
        # handle: what owns the memory; address: the ld_result inside it (the handle's own for an
        # estimate, one of its parts for a joint estimate)
        self._handle = handle
        if address is None:
            address = handle.address
        lib = _library()
        m = _capi.new(_capi.Model)
        _check(lib.ld_result_model(address, ctypes.byref(m)))
        r = _capi.new(_capi.Report)
        _check(lib.ld_result_report(address, ctypes.byref(r)))
        self.model: Model = Model._from_c(m)
        self.report: Report = Report._from_c(r)

        n = ctypes.c_size_t()
        _check(lib.ld_result_line_count(address, ctypes.byref(n)))
        lines: List[Line] = []
        for i in range(n.value):
            angle, distance, votes = ctypes.c_double(), ctypes.c_double(), ctypes.c_double()
            count = ctypes.c_size_t()
            _check(lib.ld_result_line(address, i, ctypes.byref(angle), ctypes.byref(distance), ctypes.byref(votes),
                                      None))
            xy = ctypes.POINTER(ctypes.c_float)()
            _check(lib.ld_result_line_points_ptr(address, i, ctypes.byref(xy), ctypes.byref(count)))
            points = _borrow(handle, ctypes.cast(xy, ctypes.c_void_p).value, (count.value, 2), np.float32)
            lines.append(Line(angle.value, distance.value, votes.value, points))
        self.lines: List[Line] = lines

        pv = ctypes.POINTER(ctypes.c_double)()
        sc = ctypes.POINTER(ctypes.c_double)()
        _check(lib.ld_result_scores_ptr(address, ctypes.byref(pv), ctypes.byref(sc), ctypes.byref(n)))
        self.p_values: np.ndarray = _borrow(handle, ctypes.cast(pv, ctypes.c_void_p).value, (n.value,), np.float64)
        self.scores: np.ndarray = _borrow(handle, ctypes.cast(sc, ctypes.c_void_p).value, (n.value,), np.float64)

        _check(lib.ld_result_warning_count(address, ctypes.byref(n)))
        warnings = []
        for i in range(n.value):
            text = ctypes.c_char_p()
            _check(lib.ld_result_warning(address, i, ctypes.byref(text)))
            warnings.append((text.value or b"").decode("utf-8", "replace"))
        self.warnings: List[str] = warnings

    def save_model(self, path: Union[str, "os.PathLike[str]"]) -> None:
        """Writes the model with the image's size, as ``ld_correct --save-model`` does (see
        :meth:`Model.save`)."""
        self.model.save(path, (self.report.width, self.report.height))

    def __repr__(self) -> str:
        return "Result(p=%.6g, p0=%.6g, lines=%d, points=%d, error=%.6g)" % (
            self.model.p, self.report.p0, self.report.num_lines, self.report.num_points, self.report.error)


def _merged_params(params: Optional[Params], overrides: Dict[str, Any], function: str) -> _capi.Params:
    if params is not None and not isinstance(params, Params):
        raise TypeError("params must be an ldcorrect.Params or None, got %s" % type(params).__name__)
    if overrides:
        merged = Params(**(params.as_dict() if params is not None else {}))
        for k, v in overrides.items():
            if k not in _PARAM_NAMES:
                raise TypeError("%s() got an unknown parameter %r%s (known: %s)"
                                % (function, k, _did_you_mean(k), ", ".join(_PARAM_NAMES)))
            setattr(merged, k, v)
        params = merged
    return (params if params is not None else Params())._to_c()


def estimate(image: np.ndarray, params: Optional[Params] = None, **overrides: Any) -> Result:
    """Estimates the division model of a photograph (stages 1-3 of the paper).

    :param image: (H, W) or (H, W, C) array, C = 1, 3 (BGR) or 4 (BGRA); uint8, uint16 or float32;
        at least 8x8.
    :param params: the estimation parameters (default: the paper's); ``overrides`` set single
        parameters by name, e.g. ``estimate(img, p_max=2.0, refine_method="ceres")``.
    :raises NoLinesError: the image holds no usable straight line.
    :raises TypeError: an unknown parameter name, a value of the wrong type, an image that is no array
        or of an unsupported dtype (:class:`UnsupportedFormatError`).
    :raises LdError: any other failure, e.g. an invalid parameter (the message names it).
    """
    c_params = _merged_params(params, overrides, "estimate")
    view, keep = _image_view(image, "image", writable=False)
    address = ctypes.c_void_p()
    _check(_library().ld_estimate(ctypes.byref(view), ctypes.byref(c_params), None, None, ctypes.byref(address)))
    del keep
    return Result(_Handle(address.value, "ld_result_destroy"))


class JointResult(Result):
    """The outcome of :func:`estimate_joint`: the joint estimate (``model``, ``report``, ``lines``
    of every image, the summed score curve, ``warnings``, as a :class:`Result`), ``line_images``
    (for each line, the index of the image it was found in) and ``images``, one :class:`Result` per
    input image: the joint model, with the image's own p0, score curve, lines and counts, and its
    E at the joint p0 / p."""

    def __init__(self, handle: _Handle) -> None:
        lib = _library()
        joint = ctypes.c_void_p()
        _check(lib.ld_joint_result_joint(handle.address, ctypes.byref(joint)))
        super().__init__(handle, joint.value)
        n = ctypes.c_size_t()
        _check(lib.ld_joint_result_image_count(handle.address, ctypes.byref(n)))
        images = []
        for i in range(n.value):
            part = ctypes.c_void_p()
            _check(lib.ld_joint_result_image(handle.address, i, ctypes.byref(part)))
            images.append(Result(handle, part.value))
        self.images: List[Result] = images
        index = ctypes.c_size_t()
        owners = []
        for i in range(len(self.lines)):
            _check(lib.ld_joint_result_line_image(handle.address, i, ctypes.byref(index)))
            owners.append(index.value)
        self.line_images: np.ndarray = np.array(owners, dtype=np.intp)

    def __repr__(self) -> str:
        return "JointResult(p=%.6g, p0=%.6g, images=%d, lines=%d, points=%d, error=%.6g)" % (
            self.model.p, self.report.p0, len(self.images), self.report.num_lines, self.report.num_points,
            self.report.error)


def estimate_joint(images: Sequence[np.ndarray], params: Optional[Params] = None, **overrides: Any) -> JointResult:
    """Estimates one division model from several images of one camera and lens (same size, same
    distortion), e.g. frames of a video: the lines of every image feed one estimate
    (cv::ld::estimateDivisionModelJoint). The p grid is searched in full (``fast_search`` is
    ignored); ``model`` must be "k1". Parameters as :func:`estimate`.

    :raises BadSizeError: the images differ in size (the message names the first that differs).
    :raises NoLinesError: no image has a usable line.
    """
    if isinstance(images, np.ndarray) or not isinstance(images, Sequence) or isinstance(images, (str, bytes)):
        raise TypeError("images must be a list or tuple of arrays, got %s" % type(images).__name__)
    if len(images) == 0:
        raise BadSizeError(Status.BAD_SIZE, "estimate_joint needs at least one image")
    c_params = _merged_params(params, overrides, "estimate_joint")
    views, keep = [], []
    for i, img in enumerate(images):
        v, k = _image_view(img, "images[%d]" % i, writable=False)
        views.append(v)
        keep.append(k)
    pointers = (ctypes.POINTER(_capi.Image) * len(views))(*[ctypes.pointer(v) for v in views])
    address = ctypes.c_void_p()
    _check(_library().ld_estimate_joint(pointers, len(views), ctypes.byref(c_params), None, None,
                                        ctypes.byref(address)))
    del keep
    return JointResult(_Handle(address.value, "ld_joint_result_destroy"))


# ---- OpenCV's camera models ------------------------------------------------------------------

_OPENCV_KINDS = {"rational": 0, "fisheye": 1}


@dataclass(frozen=True)
class OpenCVCamera:
    """A division model re-expressed as one of OpenCV's camera models (fitted, with the measured
    error of the fit): ``cv2.undistort(img, cam.camera_matrix, cam.dist_coeffs)`` (rational) or
    ``cv2.fisheye.undistortImage(img, K, D, Knew=K)`` (fisheye) reproduce ld's default framing.
    ``undistort_points_iterations`` is what cv2.undistortPoints needs as
    TermCriteria(COUNT, n, 0) (-1: it does not converge everywhere)."""

    kind: str                      #: "rational" or "fisheye"
    camera_matrix: np.ndarray      #: K, 3x3 float64
    dist_coeffs: np.ndarray        #: 1x8 (k1 k2 p1 p2 k3 k4 k5 k6) or 1x4 (fisheye k1..k4), float64
    image_size: Tuple[int, int]    #: (width, height) of the distorted image
    fit_radius: float              #: largest corrected radius of the fit, px
    max_error: float               #: largest error of the OpenCV map, px (distorted image)
    rms_error: float               #: root mean square of that error, px
    max_point_error: float         #: largest error of the undistorted points, px (corrected image)
    undistort_points_iterations: int


def export_opencv(model: Model, image_size: Tuple[int, int], kind: str = "rational") -> OpenCVCamera:
    """Fits OpenCV's rational ("rational", cv::ld::exportRationalModel) or fisheye ("fisheye",
    cv::ld::exportFisheyeModel) camera model to a division model for an image of ``image_size`` =
    (width, height)."""
    m = _model_arg(model)
    w, h = _size_arg(image_size, "image_size")
    if kind not in _OPENCV_KINDS:
        raise ValueError("kind must be 'rational' or 'fisheye', got %r" % (kind,))
    c = _capi.new(_capi.OpenCVCamera)
    _check(_library().ld_export_opencv(ctypes.byref(m), w, h, _OPENCV_KINDS[kind], ctypes.byref(c)))
    k = np.array(c.camera_matrix[:], dtype=np.float64).reshape(3, 3)
    d = np.array(c.dist_coeffs[:c.num_coeffs], dtype=np.float64).reshape(1, -1)
    k.flags.writeable = False
    d.flags.writeable = False
    return OpenCVCamera(kind, k, d, (c.image_width, c.image_height), c.fit_radius, c.max_error, c.rms_error,
                        c.max_point_error, c.undistort_points_iterations)


def save_opencv_export(path: Union[str, "os.PathLike[str]"], model: Model, image_size: Tuple[int, int]) -> None:
    """Writes both exports ("rational" and "fisheye" maps with the keys of OpenCV's calibration
    sample) as ``ld_correct --export-opencv`` does; format from the extension as :meth:`Model.save`."""
    m = _model_arg(model)
    w, h = _size_arg(image_size, "image_size")
    _check(_library().ld_export_opencv_save(ctypes.byref(m), w, h, _path_arg(path)))


# ---- undistortion ----------------------------------------------------------------------------

def _options(alpha: float, output_size: Optional[Tuple[int, int]], interpolation: str,
             border_value: float, fov_deg: float = 120.0) -> _capi.UndistortOptions:
    o = _capi.new(_capi.UndistortOptions)
    _check(_library().ld_undistort_options_init(ctypes.byref(o)))
    if isinstance(alpha, (str, bytes, bool)) or not isinstance(alpha, (int, float, np.integer, np.floating)):
        raise TypeError("alpha must be a number, got %r" % (alpha,))
    o.alpha = float(alpha)
    if output_size is not None:
        o.output_width, o.output_height = _size_arg(output_size, "output_size")
    try:
        o.interpolation = _INTERPOLATIONS[interpolation]
    except KeyError:
        raise ValueError("interpolation must be one of %s, got %r" % (", ".join(_INTERPOLATIONS), interpolation))
    o.border_value = float(border_value)
    if isinstance(fov_deg, (str, bytes, bool)) or not isinstance(fov_deg, (int, float, np.integer, np.floating)):
        raise TypeError("fov_deg must be a number, got %r" % (fov_deg,))
    o.fov_deg = float(fov_deg)
    return o


def _output_like(image: np.ndarray, size: Tuple[int, int]) -> np.ndarray:
    shape = (size[1], size[0]) + tuple(image.shape[2:])
    return np.zeros(shape, image.dtype)


class Undistorter:
    """Corrects many frames of one size with one model: the maps are computed once.

    :param model: the distortion model.
    :param width, height: size of the distorted frames.
    :param alpha: framing: negative keeps the model's coordinates (the paper's); 0 shows only valid
        pixels; 1 every input pixel.
    :param output_size: (width, height) of the corrected frames (default: the input's).
    :param interpolation: "nearest", "linear", "cubic" or "lanczos4".
    :param border_value: value of every channel where no input pixel maps.
    :param fov_deg: a circular fisheye (the model's singular circle inside the frame, kappa <= -1)
        is framed to this field of view across the output's diagonal, in (0, 180) degrees.

    An Undistorter may be used from several threads at once.
    """

    def __init__(self, model: Model, width: int, height: int, *, alpha: float = -1.0,
                 output_size: Optional[Tuple[int, int]] = None, interpolation: str = "linear",
                 border_value: float = 0.0, fov_deg: float = 120.0) -> None:
        self._handle = None
        lib = _library()
        m = _model_arg(model)
        w, h = _size_arg((width, height), "(width, height)")
        o = _options(alpha, output_size, interpolation, border_value, fov_deg)
        handle = ctypes.c_void_p()
        _check(lib.ld_undistorter_create(ctypes.byref(m), w, h, ctypes.byref(o),
                                         ctypes.byref(handle)))
        self._handle = handle
        w, h, ow, oh = ctypes.c_int(), ctypes.c_int(), ctypes.c_int(), ctypes.c_int()
        _check(lib.ld_undistorter_size(handle, ctypes.byref(w), ctypes.byref(h), ctypes.byref(ow), ctypes.byref(oh)))
        self.input_size: Tuple[int, int] = (w.value, h.value)
        self.output_size: Tuple[int, int] = (ow.value, oh.value)

    def __call__(self, image: np.ndarray, out: Optional[np.ndarray] = None) -> np.ndarray:
        """Corrects one frame into ``out`` (allocated when None; written in place otherwise) and
        returns it."""
        if self._handle is None:
            raise ValueError("this Undistorter is closed")
        src, keep = _image_view(image, "image", writable=False)
        if out is None:
            out = _output_like(keep, self.output_size)
        dst, _ = _image_view(out, "out", writable=True)
        _check(_library().ld_undistorter_apply(self._handle, ctypes.byref(src), ctypes.byref(dst)))
        return out

    def close(self) -> None:
        """Releases the maps now (otherwise when the object is collected). Not thread-safe: no other
        call may use this Undistorter meanwhile."""
        handle, self._handle = self._handle, None
        if handle and _lib is not None:
            _lib.ld_undistorter_destroy(handle)

    def __enter__(self) -> "Undistorter":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __del__(self) -> None:
        self.close()


def undistort(image: np.ndarray, model: Model, *, alpha: float = -1.0,
              output_size: Optional[Tuple[int, int]] = None, interpolation: str = "linear",
              border_value: float = 0.0, out: Optional[np.ndarray] = None, fov_deg: float = 120.0) -> np.ndarray:
    """The corrected image (stage 4 of the paper); see :class:`Undistorter` for the options.

    ``out``, when given, receives the result in place: its shape must be the output's
    ((height, width) plus the channels of ``image``), its dtype the image's. It may be ``image``
    itself."""
    m = _model_arg(model)
    src, keep = _image_view(image, "image", writable=False)
    o = _options(alpha, output_size, interpolation, border_value, fov_deg)
    size = (o.output_width or src.width, o.output_height or src.height)
    if out is None:
        out = _output_like(keep, size)
    dst, _ = _image_view(out, "out", writable=True)
    _check(_library().ld_undistort(ctypes.byref(src), ctypes.byref(dst), ctypes.byref(m), ctypes.byref(o)))
    return out


# ---- points ----------------------------------------------------------------------------------

def _map_points(fname: str, model: Model, points: Any, out: Optional[np.ndarray]) -> np.ndarray:
    m = _model_arg(model)
    if points is None or isinstance(points, (str, bytes)):
        raise TypeError("points must be an (N, 2) array of numbers, got %s" % type(points).__name__)
    try:
        src = np.ascontiguousarray(points, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise TypeError("points must be an (N, 2) array of numbers: %s" % e) from None
    if src.ndim == 1 and src.size == 2:
        src = src.reshape(1, 2)
    if src.ndim != 2 or src.shape[1] != 2:
        raise ValueError("points must have shape (N, 2), got %s" % (src.shape,))
    if out is None:
        out = np.empty_like(src)
    elif (out.shape != src.shape or out.dtype != np.float64 or not out.flags.c_contiguous
          or not out.flags.writeable):
        raise ValueError("out must be a writable C-contiguous float64 array of shape %s" % (src.shape,))
    _check(getattr(_library(), fname)(ctypes.byref(m), src.ctypes.data, out.ctypes.data, src.shape[0]))
    return out


def undistort_points(model: Model, points: Any, out: Optional[np.ndarray] = None) -> np.ndarray:
    """Corrected positions of distorted points, an (N, 2) float64 array (``out`` may be given, and
    may be the input itself)."""
    return _map_points("ld_undistort_points", model, points, out)


def distort_points(model: Model, points: Any, out: Optional[np.ndarray] = None) -> np.ndarray:
    """Distorted positions of corrected points; NaN for points that have none."""
    return _map_points("ld_distort_points", model, points, out)
