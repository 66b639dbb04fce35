"""ctypes declarations of ld.h, and the loading of libld_c.so.

Every structure here mirrors ld.h field for field; the library checks ``struct_size`` on each call,
so a layout that drifted from the header fails loudly with LD_ERROR_STRUCT_SIZE instead of
corrupting memory.
"""
from __future__ import annotations

import ctypes
import ctypes.util
import os
import pathlib
from ctypes import POINTER, c_char_p, c_double, c_float, c_int, c_size_t, c_ssize_t, c_void_p

#: The major version of ld.h these declarations follow (ABI rule 1 of ld.h).
ABI_MAJOR = 0


class Image(ctypes.Structure):
    _fields_ = [
        ("struct_size", c_size_t),
        ("data", c_void_p),
        ("size", c_size_t),
        ("width", c_int),
        ("height", c_int),
        ("stride", c_ssize_t),  # ptrdiff_t
        ("channels", c_int),
        ("depth", c_int),
    ]


class Params(ctypes.Structure):
    _fields_ = [
        ("struct_size", c_size_t),
        ("canny_sigma", c_double),
        ("canny_low", c_double),
        ("canny_high", c_double),
        ("max_distance", c_double),
        ("max_angle", c_double),
        ("max_lines", c_int),
        ("angle_step", c_double),
        ("distance_step", c_double),
        ("p_min", c_double),
        ("p_max", c_double),
        ("p_step", c_double),
        ("min_length", c_int),
        ("min_angle_sep", c_double),
        ("min_distance_sep", c_double),
        ("fast_search", c_int),
        ("refine_method", c_int),
        ("model", c_int),
        ("newton_step", c_double),
        ("newton_tolerance", c_double),
        ("max_iterations", c_int),
        ("cross_check_tolerance", c_double),
        # appended to the first layout (ABI rule 2)
        ("subpixel_edges", c_int),
        ("refine_tolerance", c_double),
        # appended after refine_tolerance (ABI rule 2)
        ("extend_strong_lenses", c_int),
        # appended after extend_strong_lenses (ABI rule 2)
        ("reduce_large_images", c_int),
    ]


class ParamInfo(ctypes.Structure):
    _fields_ = [
        ("struct_size", c_size_t),
        ("name", c_char_p),
        ("cli_flag", c_char_p),
        ("cxx_name", c_char_p),
        ("offset", c_size_t),
        ("type", c_int),
        ("stage", c_int),
        ("default_value", c_double),
        ("min_value", c_double),
        ("max_value", c_double),
        ("min_exclusive", c_int),
        ("max_exclusive", c_int),
        ("choices", c_char_p),
        ("help", c_char_p),
    ]


class Model(ctypes.Structure):
    _fields_ = [
        ("struct_size", c_size_t),
        ("k1", c_double),
        ("k2", c_double),
        ("cx", c_double),
        ("cy", c_double),
        ("p", c_double),
    ]


class Report(ctypes.Structure):
    _fields_ = [
        ("struct_size", c_size_t),
        ("width", c_int),
        ("height", c_int),
        ("lines_found", c_int),
        ("r_max", c_double),
        ("p0", c_double),
        ("p", c_double),
        ("k1", c_double),
        ("cx", c_double),
        ("cy", c_double),
        ("error0", c_double),
        ("error", c_double),
        ("num_edge_points", c_int),
        ("num_lines", c_int),
        ("num_points", c_int),
        ("iterations", c_int),
        ("converged", c_int),
        ("time_edges_ms", c_double),
        ("time_hough_ms", c_double),
        ("time_association_ms", c_double),
        ("time_refine_ms", c_double),
        ("time_total_ms", c_double),
        # how far to trust the estimate (appended to the first layout)
        ("refined_by", c_int),
        ("fitted_model", c_int),
        ("p_std", c_double),
        ("corner_px", c_double),
        ("reach", c_double),
        ("line_agreement", c_double),
        ("line_spread_p", c_double),
        ("peak_prominence", c_double),
        ("p_searched_min", c_double),
        ("p_searched_max", c_double),
        ("at_range_end", c_int),
        ("reliable", c_int),
        ("center_std_x", c_double),
        ("center_std_y", c_double),
        ("k2_std", c_double),
        # a circular fisheye (appended)
        ("kappa", c_double),
        ("kappa_std", c_double),
        ("image_circle_radius", c_double),
        ("search_radius", c_double),
        # appended
        ("image_px", c_double),
        # appended
        ("working_width", c_int),
        ("working_height", c_int),
    ]


class UndistortOptions(ctypes.Structure):
    _fields_ = [
        ("struct_size", c_size_t),
        ("alpha", c_double),
        ("output_width", c_int),
        ("output_height", c_int),
        ("interpolation", c_int),
        ("border_value", c_double),
        ("fov_deg", c_double),
    ]


class OpenCVCamera(ctypes.Structure):
    _fields_ = [
        ("struct_size", c_size_t),
        ("model", c_int),
        ("image_width", c_int),
        ("image_height", c_int),
        ("camera_matrix", c_double * 9),
        ("num_coeffs", c_int),
        ("dist_coeffs", c_double * 8),
        ("fit_radius", c_double),
        ("max_error", c_double),
        ("rms_error", c_double),
        ("max_point_error", c_double),
        ("undistort_points_iterations", c_int),
    ]


def new(struct_type):
    """An instance of a ld.h struct with its struct_size set (ABI rule 2)."""
    s = struct_type()
    s.struct_size = ctypes.sizeof(struct_type)
    return s


_PROTOTYPES = {
    # name: (restype, argtypes)
    "ld_status_string": (c_char_p, [c_int]),
    "ld_last_error_message": (c_char_p, []),
    "ld_version": (c_int, []),
    "ld_params_init": (c_int, [POINTER(Params)]),
    "ld_param_count": (c_size_t, []),
    "ld_param_describe": (c_int, [c_size_t, POINTER(ParamInfo)]),
    "ld_model_from_p": (c_int, [c_double, c_int, c_int, POINTER(Model)]),
    "ld_estimate": (c_int, [POINTER(Image), POINTER(Params), POINTER(Model), POINTER(Report), POINTER(c_void_p)]),
    "ld_result_destroy": (None, [c_void_p]),
    "ld_result_model": (c_int, [c_void_p, POINTER(Model)]),
    "ld_result_report": (c_int, [c_void_p, POINTER(Report)]),
    "ld_result_line_count": (c_int, [c_void_p, POINTER(c_size_t)]),
    "ld_result_line": (c_int, [c_void_p, c_size_t, POINTER(c_double), POINTER(c_double), POINTER(c_double),
                               POINTER(c_size_t)]),
    "ld_result_line_points": (c_int, [c_void_p, c_size_t, POINTER(c_double), c_size_t, POINTER(c_size_t)]),
    "ld_result_line_points_ptr": (c_int, [c_void_p, c_size_t, POINTER(POINTER(c_float)), POINTER(c_size_t)]),
    "ld_result_scores": (c_int, [c_void_p, POINTER(c_double), POINTER(c_double), c_size_t, POINTER(c_size_t)]),
    "ld_result_scores_ptr": (c_int, [c_void_p, POINTER(POINTER(c_double)), POINTER(POINTER(c_double)),
                                     POINTER(c_size_t)]),
    "ld_result_warning_count": (c_int, [c_void_p, POINTER(c_size_t)]),
    "ld_result_warning": (c_int, [c_void_p, c_size_t, POINTER(c_char_p)]),
    "ld_undistort_options_init": (c_int, [POINTER(UndistortOptions)]),
    "ld_undistort": (c_int, [POINTER(Image), POINTER(Image), POINTER(Model), POINTER(UndistortOptions)]),
    "ld_undistorter_create": (c_int, [POINTER(Model), c_int, c_int, POINTER(UndistortOptions), POINTER(c_void_p)]),
    "ld_undistorter_apply": (c_int, [c_void_p, POINTER(Image), POINTER(Image)]),
    "ld_undistorter_size": (c_int, [c_void_p, POINTER(c_int), POINTER(c_int), POINTER(c_int), POINTER(c_int)]),
    "ld_undistorter_destroy": (None, [c_void_p]),
    "ld_undistort_points": (c_int, [POINTER(Model), c_void_p, c_void_p, c_size_t]),
    "ld_distort_points": (c_int, [POINTER(Model), c_void_p, c_void_p, c_size_t]),
    # the last section of ld.h: joint estimates, model files, OpenCV's camera models
    "ld_estimate_joint": (c_int, [POINTER(POINTER(Image)), c_size_t, POINTER(Params), POINTER(Model), POINTER(Report),
                                  POINTER(c_void_p)]),
    "ld_joint_result_destroy": (None, [c_void_p]),
    "ld_joint_result_joint": (c_int, [c_void_p, POINTER(c_void_p)]),
    "ld_joint_result_image_count": (c_int, [c_void_p, POINTER(c_size_t)]),
    "ld_joint_result_image": (c_int, [c_void_p, c_size_t, POINTER(c_void_p)]),
    "ld_joint_result_line_image": (c_int, [c_void_p, c_size_t, POINTER(c_size_t)]),
    "ld_model_save": (c_int, [POINTER(Model), c_int, c_int, c_char_p]),
    "ld_model_load": (c_int, [c_char_p, POINTER(Model), POINTER(c_int), POINTER(c_int)]),
    "ld_export_opencv": (c_int, [POINTER(Model), c_int, c_int, c_int, POINTER(OpenCVCamera)]),
    "ld_export_opencv_save": (c_int, [POINTER(Model), c_int, c_int, c_char_p]),
}


def _candidates():
    """Where libld_c is looked for, in order: LD_C_LIBRARY (a path; when set, the only candidate),
    the directories of LD_LIBRARY_PATH (an override too), the library bundled in the package's own
    folder (what `pip install` puts there), then the system's library path."""
    env = os.environ.get("LD_C_LIBRARY")
    if env:
        # An explicit choice is final: never fall back to another copy of the library.
        yield env
        return
    names = ("libld_c.so.%d" % ABI_MAJOR, "libld_c.%d.dylib" % ABI_MAJOR, "ld_c.dll")
    for d in os.environ.get("LD_LIBRARY_PATH", "").split(os.pathsep):
        for name in names:
            if d and os.path.isfile(os.path.join(d, name)):
                yield os.path.join(d, name)
    here = pathlib.Path(__file__).resolve().parent
    for pattern in ("libld_c.so*", "libld_c*.dylib", "ld_c*.dll"):
        for p in sorted(here.glob(pattern)):
            yield str(p)
    found = ctypes.util.find_library("ld_c")
    if found:
        yield found
    yield "libld_c.so.%d" % ABI_MAJOR


def load() -> ctypes.CDLL:
    """Loads libld_c and declares its functions; raises OSError saying where it looked."""
    tried = []
    for name in _candidates():
        try:
            lib = ctypes.CDLL(name)
        except OSError as e:
            tried.append("%s (%s)" % (name, e))
            continue
        for fname, (restype, argtypes) in _PROTOTYPES.items():
            f = getattr(lib, fname)
            f.restype = restype
            f.argtypes = argtypes
        major = lib.ld_version() // 10000
        if major != ABI_MAJOR:
            raise OSError("%s is ld %d.x; this package speaks the ABI of ld %d.x" % (name, major, ABI_MAJOR))
        lib._ldcorrect_path = name  # where it came from, for ldcorrect.library_path()
        return lib
    raise OSError("cannot load ld's C library (set LD_C_LIBRARY to the path of libld_c.so); tried: "
                  + "; ".join(tried))
