"""PGM/PPM (Netpbm P2, P3, P5, P6) reading and writing with numpy alone.

Colour images come out BGR, ld's (and OpenCV's) channel order; 16-bit files (maxval > 255) come out
as native uint16.
"""
from __future__ import annotations

import os
from typing import List, Tuple, Union

import numpy as np

PathLike = Union[str, "os.PathLike[str]"]


def _header(data: bytes) -> Tuple[bytes, List[int], int]:
    """Magic, [width, height, maxval] and the offset of the first sample."""
    if len(data) < 2 or data[0:1] != b"P" or data[1:2] not in (b"2", b"3", b"5", b"6"):
        raise ValueError("not a PGM/PPM file (P2, P3, P5 or P6)")
    magic = data[:2]
    values: List[int] = []
    i = 2
    while len(values) < 3:
        while i < len(data) and data[i:i + 1].isspace():
            i += 1
        if data[i:i + 1] == b"#":
            while i < len(data) and data[i:i + 1] not in (b"\n", b"\r"):
                i += 1
            continue
        start = i
        while i < len(data) and data[i:i + 1].isdigit():
            i += 1
        if start == i:
            raise ValueError("malformed PGM/PPM header")
        values.append(int(data[start:i]))
    if i >= len(data) or not data[i:i + 1].isspace():
        raise ValueError("malformed PGM/PPM header")
    return magic, values, i + 1


def read_pnm(path: PathLike) -> np.ndarray:
    """Reads a PGM (gray, (H, W)) or PPM (colour, (H, W, 3) BGR) file; uint8, or uint16 when its
    maxval exceeds 255."""
    with open(path, "rb") as f:
        data = f.read()
    magic, (width, height, maxval), offset = _header(data)
    if width <= 0 or height <= 0 or not 0 < maxval <= 65535:
        raise ValueError("%s: bad PGM/PPM size %dx%d or maxval %d" % (path, width, height, maxval))
    channels = 3 if magic in (b"P3", b"P6") else 1
    count = width * height * channels
    dtype = np.dtype(">u2") if maxval > 255 else np.dtype(np.uint8)
    if magic in (b"P5", b"P6"):
        if len(data) - offset < count * dtype.itemsize:
            raise ValueError("%s is truncated" % (path,))
        samples = np.frombuffer(data, dtype=dtype, count=count, offset=offset)
    else:
        samples = np.array(data[offset:].split()[:count], dtype=np.int64)
        if samples.size < count:
            raise ValueError("%s is truncated" % (path,))
    out = samples.astype(np.uint16 if maxval > 255 else np.uint8)
    out = out.reshape((height, width, channels) if channels == 3 else (height, width))
    if channels == 3:
        out = np.ascontiguousarray(out[:, :, ::-1])
    return out


def write_pnm(path: PathLike, image: np.ndarray) -> None:
    """Writes a binary PGM ((H, W) or (H, W, 1)) or PPM ((H, W, 3), BGR) of uint8 or uint16."""
    a = np.asarray(image)
    if a.ndim == 3 and a.shape[2] == 1:
        a = a[:, :, 0]
    if a.dtype not in (np.uint8, np.uint16):
        raise ValueError("PGM/PPM holds uint8 or uint16 samples, got %s" % (a.dtype,))
    if a.ndim == 2:
        magic = b"P5"
    elif a.ndim == 3 and a.shape[2] in (3, 4):
        magic = b"P6"
        a = a[:, :, 2::-1]  # BGR(A) -> RGB
    else:
        raise ValueError("cannot write an image of shape %s as PGM/PPM" % (a.shape,))
    maxval = 65535 if a.dtype == np.uint16 else 255
    body = np.ascontiguousarray(a, dtype=">u2" if maxval > 255 else np.uint8).tobytes()
    with open(path, "wb") as f:
        f.write(b"%s\n%d %d\n%d\n" % (magic, a.shape[1], a.shape[0], maxval))
        f.write(body)
