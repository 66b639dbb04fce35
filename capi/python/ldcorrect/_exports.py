"""OpenCV's camera models fitted to a division model (ld_export_opencv, ld_export_opencv_save)."""
from __future__ import annotations

import ctypes
import os
from dataclasses import dataclass
from typing import Tuple, Union

import numpy as np

from . import _capi
from ._errors import _check
from ._loader import _library
from ._model import Model, _model_arg, _path_arg, _size_arg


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
