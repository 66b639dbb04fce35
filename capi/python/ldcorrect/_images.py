"""numpy arrays as ld_image views of their memory (copied only when the library cannot take their
layout), and the library's memory as read-only numpy arrays."""
from __future__ import annotations

from typing import Any, Optional, Tuple

import numpy as np

from . import _capi
from ._errors import BadSizeError, Status, UnsupportedFormatError


_DEPTHS = {np.dtype(np.uint8): 0, np.dtype(np.uint16): 1, np.dtype(np.float32): 2}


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
