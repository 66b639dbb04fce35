"""Undistortion: the options of ld_undistort_options, the Undistorter that computes the maps once
for many frames, and the one-shot undistort."""
from __future__ import annotations

import ctypes
from typing import Optional, Tuple

import numpy as np

from . import _capi, _loader
from ._errors import _check
from ._images import _image_view
from ._loader import _library
from ._model import Model, _model_arg, _size_arg


_INTERPOLATIONS = {"nearest": 0, "linear": 1, "cubic": 2, "lanczos4": 4}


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
        if handle and _loader._lib is not None:
            _loader._lib.ld_undistorter_destroy(handle)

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
