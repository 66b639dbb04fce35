"""Estimation: estimate and estimate_joint, their Report, Line, Result and JointResult, and the
handle that keeps the library's result alive as long as anything views its memory."""
from __future__ import annotations

import ctypes
import os
from dataclasses import dataclass
from typing import Any, List, Optional, Sequence, Union

import numpy as np

from . import _capi, _loader
from ._errors import BadSizeError, Status, _check
from ._images import _borrow, _image_view
from ._loader import _library
from ._model import Model
from ._params import Params, _merged_params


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
    fitted_model: str         #: "k1", "k1-center", "k1k2-center" or "k1k2" (k1 after a fallback)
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
    k2_std: float             #: standard deviation of k2 (k1k2-center, k1k2)
    #: k1 r_max^2, defined for every lens; a circular fisheye (singular circle inside the frame,
    #: kappa <= -1) has no p: p and p_std are NaN
    kappa: float
    kappa_std: float
    image_circle_radius: float  #: a circular fisheye's image circle, px (0: none)
    search_radius: float      #: the radius p0 and the Hough curve's p are about
    image_px: float           #: what one standard deviation moves the pixels by, RMS over the frame
    #: the size the estimate worked at: the photo's, or a large photo halved (reduce_large_images)
    working_width: int
    working_height: int

    @staticmethod
    def _from_c(r: _capi.Report) -> "Report":
        values = {name: getattr(r, name) for name, _ in _capi.Report._fields_ if name != "struct_size"}
        for flag in ("lines_found", "converged", "at_range_end", "reliable"):
            values[flag] = bool(values[flag])
        values["refined_by"] = {0: "newton", 1: "ceres"}.get(values["refined_by"], "newton")
        values["fitted_model"] = {0: "k1", 1: "k1-center", 2: "k1k2-center", 3: "k1k2"}.get(values["fitted_model"], "k1")
        return Report(**values)

    @property
    def uncertainty(self) -> dict:
        """``{"p_std": ..., "kappa_std": ..., "corner_px": ..., "image_px": ...}``, as ld_correct --json
        writes it."""
        return {"p_std": self.p_std, "kappa_std": self.kappa_std, "corner_px": self.corner_px,
                "image_px": self.image_px}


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
        if address and _loader._lib is not None:
            getattr(_loader._lib, self._destroy)(address)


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
    ignored). With ``model`` "k1" and two images or more, a strong barrel lens (kappa <= -0.4) gets
    k2 and the centre too, any other lens k2 about the image centre, where the lines determine them
    and predict the other photos' lines better (``report.fitted_model`` says which); "k1-center",
    "k1k2-center" and "k1k2" fit that model. Parameters as :func:`estimate`.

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
