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
import enum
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
    "Params", "Model", "Report", "Line", "Result", "Undistorter",
    "estimate", "undistort", "undistort_points", "distort_points", "version", "version_info",
    "read_pnm", "write_pnm", "REFINE_NEWTON", "REFINE_CERES", "REFINE_BOTH",
    "MODEL_K1", "MODEL_K1_CENTER", "MODEL_K1K2_CENTER",
]

REFINE_NEWTON, REFINE_CERES, REFINE_BOTH = 0, 1, 2
MODEL_K1, MODEL_K1_CENTER, MODEL_K1K2_CENTER = 0, 1, 2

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

    Names are those of ld.h's ld_params (canny_sigma, canny_low, canny_high, max_distance, max_angle,
    max_lines, angle_step, distance_step, p_min, p_max, p_step, min_length, min_angle_sep,
    min_distance_sep, fast_search, refine_method, model, newton_step, newton_tolerance,
    max_iterations, cross_check_tolerance). Angles are in degrees, distances in pixels. The library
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
    refine_method: int
    model: int
    newton_step: float
    newton_tolerance: float
    max_iterations: int
    cross_check_tolerance: float

    def __init__(self, **overrides: Any) -> None:
        c = _capi.new(_capi.Params)
        _check(_library().ld_params_init(ctypes.byref(c)))
        for name in _PARAM_NAMES:
            value = getattr(c, name)
            object.__setattr__(self, name, bool(value) if name == "fast_search" else value)
        for name, value in overrides.items():
            setattr(self, name, value)

    def __setattr__(self, name: str, value: Any) -> None:
        if name not in _PARAM_NAMES:
            raise AttributeError("ldcorrect.Params has no parameter %r (known: %s)" % (name, ", ".join(_PARAM_NAMES)))
        object.__setattr__(self, name, value)

    def as_dict(self) -> Dict[str, Any]:
        return {name: getattr(self, name) for name in _PARAM_NAMES}

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Params) and self.as_dict() == other.as_dict()

    def __repr__(self) -> str:
        return "Params(%s)" % ", ".join("%s=%r" % kv for kv in self.as_dict().items())

    def _to_c(self) -> _capi.Params:
        c = _capi.new(_capi.Params)
        for name in _PARAM_NAMES:
            value = getattr(self, name)
            kind = dict(_capi.Params._fields_)[name]
            if kind is ctypes.c_int:
                if isinstance(value, float) and not value.is_integer():
                    raise TypeError("parameter %s must be an integer, got %r" % (name, value))
                value = int(value)
            else:
                value = float(value)
            setattr(c, name, value)
        return c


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


# ---- images ----------------------------------------------------------------------------------

def _image_view(arr: np.ndarray, name: str, writable: bool) -> Tuple[_capi.Image, np.ndarray]:
    """An ld_image over arr's memory, and the array it points to (a copy when arr's layout is not
    one the library takes). Outputs are never copied: a wrong layout raises."""
    if not isinstance(arr, np.ndarray):
        if writable:
            raise TypeError("%s must be a numpy array, got %s" % (name, type(arr).__name__))
        arr = np.asarray(arr)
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
        arr = np.ascontiguousarray(arr)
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
    """Exposes memory owned by a library handle to numpy, keeping the handle's owner alive."""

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

    @staticmethod
    def _from_c(r: _capi.Report) -> "Report":
        values = {name: getattr(r, name) for name, _ in _capi.Report._fields_ if name != "struct_size"}
        values["lines_found"] = bool(values["lines_found"])
        values["converged"] = bool(values["converged"])
        return Report(**values)


@dataclass(frozen=True)
class Line:
    """A detected line: cos(angle) x + sin(angle) y + distance = 0 in corrected coordinates (angle
    in radians), its Hough votes, and its edge points in the distorted image: a read-only
    ``(n, 2)`` float32 array that views the result's memory (no copy)."""

    angle: float
    distance: float
    votes: float
    points: np.ndarray


class Result:
    """The outcome of :func:`estimate`: ``model``, ``report``, ``lines``, the Hough score curve
    (``p_values``, ``scores``) and ``warnings``. The arrays view memory of the library's result
    handle, which lives as long as any of them (or this object) does."""

    def __init__(self, handle: ctypes.c_void_p) -> None:
        self._handle = handle
        lib = _library()
        m = _capi.new(_capi.Model)
        _check(lib.ld_result_model(handle, ctypes.byref(m)))
        r = _capi.new(_capi.Report)
        _check(lib.ld_result_report(handle, ctypes.byref(r)))
        self.model: Model = Model._from_c(m)
        self.report: Report = Report._from_c(r)

        n = ctypes.c_size_t()
        _check(lib.ld_result_line_count(handle, ctypes.byref(n)))
        lines: List[Line] = []
        for i in range(n.value):
            angle, distance, votes = ctypes.c_double(), ctypes.c_double(), ctypes.c_double()
            count = ctypes.c_size_t()
            _check(lib.ld_result_line(handle, i, ctypes.byref(angle), ctypes.byref(distance), ctypes.byref(votes),
                                      None))
            xy = ctypes.POINTER(ctypes.c_float)()
            _check(lib.ld_result_line_points_ptr(handle, i, ctypes.byref(xy), ctypes.byref(count)))
            address = ctypes.cast(xy, ctypes.c_void_p).value
            points = _borrow(self, address, (count.value, 2), np.float32)
            lines.append(Line(angle.value, distance.value, votes.value, points))
        self.lines: List[Line] = lines

        pv = ctypes.POINTER(ctypes.c_double)()
        sc = ctypes.POINTER(ctypes.c_double)()
        _check(lib.ld_result_scores_ptr(handle, ctypes.byref(pv), ctypes.byref(sc), ctypes.byref(n)))
        self.p_values: np.ndarray = _borrow(self, ctypes.cast(pv, ctypes.c_void_p).value, (n.value,), np.float64)
        self.scores: np.ndarray = _borrow(self, ctypes.cast(sc, ctypes.c_void_p).value, (n.value,), np.float64)

        _check(lib.ld_result_warning_count(handle, ctypes.byref(n)))
        warnings = []
        for i in range(n.value):
            text = ctypes.c_char_p()
            _check(lib.ld_result_warning(handle, i, ctypes.byref(text)))
            warnings.append((text.value or b"").decode("utf-8", "replace"))
        self.warnings: List[str] = warnings

    def __del__(self) -> None:
        handle, self._handle = getattr(self, "_handle", None), None
        if handle and _lib is not None:
            _lib.ld_result_destroy(handle)

    def __repr__(self) -> str:
        return "Result(p=%.6g, p0=%.6g, lines=%d, points=%d, error=%.6g)" % (
            self.model.p, self.report.p0, self.report.num_lines, self.report.num_points, self.report.error)


def estimate(image: np.ndarray, params: Optional[Params] = None, **overrides: Any) -> Result:
    """Estimates the division model of a photograph (stages 1-3 of the paper).

    :param image: (H, W) or (H, W, C) array, C = 1, 3 (BGR) or 4 (BGRA); uint8, uint16 or float32;
        at least 8x8.
    :param params: the estimation parameters (default: the paper's); ``overrides`` set single
        parameters by name, e.g. ``estimate(img, p_max=2.0)``.
    :raises NoLinesError: the image holds no usable straight line.
    :raises LdError: any other failure, e.g. an invalid parameter (the message names it).
    """
    if overrides:
        merged = Params(**(params.as_dict() if params is not None else {}))
        for k, v in overrides.items():
            setattr(merged, k, v)
        params = merged
    c_params = (params if params is not None else Params())._to_c()
    view, keep = _image_view(image, "image", writable=False)
    handle = ctypes.c_void_p()
    _check(_library().ld_estimate(ctypes.byref(view), ctypes.byref(c_params), None, None, ctypes.byref(handle)))
    del keep
    return Result(handle)


# ---- undistortion ----------------------------------------------------------------------------

def _options(alpha: float, output_size: Optional[Tuple[int, int]], interpolation: str,
             border_value: float) -> _capi.UndistortOptions:
    o = _capi.new(_capi.UndistortOptions)
    _check(_library().ld_undistort_options_init(ctypes.byref(o)))
    o.alpha = float(alpha)
    if output_size is not None:
        o.output_width, o.output_height = int(output_size[0]), int(output_size[1])
    try:
        o.interpolation = _INTERPOLATIONS[interpolation]
    except KeyError:
        raise ValueError("interpolation must be one of %s, got %r" % (", ".join(_INTERPOLATIONS), interpolation))
    o.border_value = float(border_value)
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

    An Undistorter may be used from several threads at once.
    """

    def __init__(self, model: Model, width: int, height: int, *, alpha: float = -1.0,
                 output_size: Optional[Tuple[int, int]] = None, interpolation: str = "linear",
                 border_value: float = 0.0) -> None:
        self._handle = None
        lib = _library()
        o = _options(alpha, output_size, interpolation, border_value)
        m = model._to_c()
        handle = ctypes.c_void_p()
        _check(lib.ld_undistorter_create(ctypes.byref(m), int(width), int(height), ctypes.byref(o),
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
              border_value: float = 0.0, out: Optional[np.ndarray] = None) -> np.ndarray:
    """The corrected image (stage 4 of the paper); see :class:`Undistorter` for the options.

    ``out``, when given, receives the result in place: its shape must be the output's
    ((height, width) plus the channels of ``image``), its dtype the image's. It may be ``image``
    itself."""
    src, keep = _image_view(image, "image", writable=False)
    o = _options(alpha, output_size, interpolation, border_value)
    size = (o.output_width or src.width, o.output_height or src.height)
    if out is None:
        out = _output_like(keep, size)
    dst, _ = _image_view(out, "out", writable=True)
    m = model._to_c()
    _check(_library().ld_undistort(ctypes.byref(src), ctypes.byref(dst), ctypes.byref(m), ctypes.byref(o)))
    return out


# ---- points ----------------------------------------------------------------------------------

def _map_points(fname: str, model: Model, points: Any, out: Optional[np.ndarray]) -> np.ndarray:
    src = np.ascontiguousarray(points, dtype=np.float64)
    if src.ndim == 1 and src.size == 2:
        src = src.reshape(1, 2)
    if src.ndim != 2 or src.shape[1] != 2:
        raise ValueError("points must have shape (N, 2), got %s" % (src.shape,))
    if out is None:
        out = np.empty_like(src)
    elif (out.shape != src.shape or out.dtype != np.float64 or not out.flags.c_contiguous
          or not out.flags.writeable):
        raise ValueError("out must be a writable C-contiguous float64 array of shape %s" % (src.shape,))
    m = model._to_c()
    _check(getattr(_library(), fname)(ctypes.byref(m), src.ctypes.data, out.ctypes.data, src.shape[0]))
    return out


def undistort_points(model: Model, points: Any, out: Optional[np.ndarray] = None) -> np.ndarray:
    """Corrected positions of distorted points, an (N, 2) float64 array (``out`` may be given, and
    may be the input itself)."""
    return _map_points("ld_undistort_points", model, points, out)


def distort_points(model: Model, points: Any, out: Optional[np.ndarray] = None) -> np.ndarray:
    """Distorted positions of corrected points; NaN for points that have none."""
    return _map_points("ld_distort_points", model, points, out)
