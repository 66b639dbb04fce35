"""The division model (ld_model): made from p, saved and loaded as the C++ library does, and the
points it maps (ld_undistort_points, ld_distort_points); the checks of the arguments that name a
model, an image size or a path."""
from __future__ import annotations

import ctypes
import os
from dataclasses import dataclass
from typing import Any, Optional, Tuple, Union

import numpy as np

from . import _capi
from ._errors import _check
from ._loader import _library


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
