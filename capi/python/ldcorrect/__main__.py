"""python -m ldcorrect IMAGE [IMAGE...] [-o OUTPUT] [--json PATH|-] [estimation parameters]

Estimates the lens distortion of each image and, with -o, writes the corrected image (with several
inputs, -o names a folder). Reads and writes PGM/PPM with numpy alone; other formats work when
OpenCV's or Pillow's Python package is installed. Exit status: 0 when every image succeeded, 1
when any failed (each failure is one line on stderr), 2 for bad usage.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

import ldcorrect

_PNM = (".pgm", ".ppm", ".pnm")


def _param_options() -> List[Tuple[str, str, Dict[str, Any]]]:
    """Every estimation parameter of the library's table as ld_correct spells its option: (option,
    field, argparse keywords). A bool's option turns it off, as ld_correct's --pixel-edges does."""
    defaults = ldcorrect.Params()
    known = defaults.as_dict()
    out = []
    for info in ldcorrect.param_info():
        if info.name not in known:
            continue  # a newer library than this package: its new fields keep their defaults
        kwargs: Dict[str, Any] = {"default": None}
        if info.type == "bool":
            kwargs.update(action="store_const", const=False, help="turns off: %s (on by default)" % info.help)
        else:
            value = getattr(defaults, info.name)
            if info.type == "enum":
                kwargs.update(choices=info.choices, help="%s (default %s)" % (info.help, value.label))
            else:
                kwargs.update(type=int if info.type == "int" else float,
                              help="%s (default %s)" % (info.help, value))
        out.append(("--" + info.cli_flag, info.name, kwargs))
    return out


def read_image(path: str) -> np.ndarray:
    """Reads PGM/PPM with numpy; other formats through cv2 or PIL when one is installed."""
    if path.lower().endswith(_PNM):
        return ldcorrect.read_pnm(path)
    try:
        import cv2  # type: ignore

        img = cv2.imread(path, cv2.IMREAD_UNCHANGED)
        if img is None:
            raise ValueError("cannot read %s (not an image?)" % path)
        return img
    except ImportError:
        pass
    try:
        from PIL import Image  # type: ignore

        with Image.open(path) as im:
            a = np.asarray(im)
        if a.ndim == 3 and a.shape[2] in (3, 4):
            a = np.ascontiguousarray(a[:, :, [2, 1, 0] + ([3] if a.shape[2] == 4 else [])])
        return a
    except ImportError:
        raise ValueError("%s: only PGM/PPM can be read without OpenCV's or Pillow's Python package" % path)


def write_image(path: str, img: np.ndarray) -> None:
    if path.lower().endswith(_PNM):
        if img.ndim == 3 and img.shape[2] == 4:
            img = img[:, :, :3]
        ldcorrect.write_pnm(path, img)
        return
    try:
        import cv2  # type: ignore

        if not cv2.imwrite(path, img):
            raise ValueError("cannot write %s" % path)
        return
    except ImportError:
        pass
    try:
        from PIL import Image  # type: ignore

        a = img[:, :, [2, 1, 0] + ([3] if img.shape[2] == 4 else [])] if img.ndim == 3 else img
        Image.fromarray(np.ascontiguousarray(a)).save(path)
    except ImportError:
        raise ValueError("%s: only PGM/PPM can be written without OpenCV's or Pillow's Python package" % path)


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m ldcorrect",
                                description="Corrects radial lens distortion automatically (division model, "
                                            "IPOL 2014).")
    p.add_argument("inputs", nargs="+", metavar="IMAGE")
    p.add_argument("-o", "--output", help="corrected image (a folder with several inputs)")
    p.add_argument("--json", metavar="PATH", help="write the results as JSON to PATH ('-' for stdout)")
    p.add_argument("--alpha", type=float, default=-1.0,
                   help="framing: <0 the model's coordinates (default), 0 valid pixels only, 1 all input pixels")
    p.add_argument("--interpolation", default="linear", choices=["nearest", "linear", "cubic", "lanczos4"])
    for opt, field, kwargs in _param_options():
        p.add_argument(opt, dest=field, **kwargs)
    p.add_argument("--version", action="version", version="ldcorrect %s" % ldcorrect.version())
    return p


def _record(path: str, img: np.ndarray, result: "ldcorrect.Result", undistort_ms: float) -> Dict[str, Any]:
    r, m = result.report, result.model
    return {
        "image": path, "width": int(img.shape[1]), "height": int(img.shape[0]),
        "model": {"k1": m.k1, "k2": m.k2, "cx": m.cx, "cy": m.cy, "p": m.p},
        "p0": r.p0, "error0": r.error0, "error": r.error, "num_lines": r.num_lines, "num_points": r.num_points,
        "refined_by": r.refined_by, "fitted_model": r.fitted_model,
        "uncertainty": r.uncertainty,
        "evidence": {"num_lines": r.num_lines, "num_points": r.num_points, "reach": r.reach,
                     "line_agreement": r.line_agreement, "line_spread_p": r.line_spread_p,
                     "peak_prominence": r.peak_prominence, "p_searched": [r.p_searched_min, r.p_searched_max],
                     "search_radius": r.search_radius, "at_range_end": r.at_range_end,
                     "working_size": [r.working_width, r.working_height]},
        "reliable": r.reliable, "warnings": list(result.warnings),
        "timings_ms": {"edges": r.time_edges_ms, "hough": r.time_hough_ms + r.time_association_ms,
                       "refine": r.time_refine_ms, "undistort": undistort_ms, "total": r.time_total_ms},
    }


def main(argv: Optional[Sequence[str]] = None) -> int:
    try:
        parser = _parser()
    except OSError as e:  # the C library could not be loaded
        print("ldcorrect: %s" % e, file=sys.stderr)
        return 1
    args = parser.parse_args(argv)
    overrides = {field: getattr(args, field) for _, field, _ in _param_options() if getattr(args, field) is not None}
    several = len(args.inputs) > 1
    if args.output and several:
        os.makedirs(args.output, exist_ok=True)
    records: List[Dict[str, Any]] = []
    failures = 0
    for path in args.inputs:
        try:
            img = read_image(path)
            result = ldcorrect.estimate(img, **overrides)
            undistort_ms = 0.0
            if args.output:
                out = os.path.join(args.output, os.path.basename(path)) if several else args.output
                t = time.perf_counter()
                fixed = ldcorrect.undistort(img, result.model, alpha=args.alpha, interpolation=args.interpolation)
                undistort_ms = (time.perf_counter() - t) * 1000.0
                write_image(out, fixed)
            records.append(_record(path, img, result, undistort_ms))
            if args.json is None:
                print("%s: p = %.6f (p0 = %.2f), k1 = %.6g, %d lines, %d points, E = %.4g px^2"
                      % (path, result.model.p, result.report.p0, result.model.k1, result.report.num_lines,
                         result.report.num_points, result.report.error))
        except (ldcorrect.LdError, OSError, ValueError) as e:
            failures += 1
            print("ldcorrect: %s: %s" % (path, str(e).replace("\n", " ")), file=sys.stderr)
    if args.json is not None:
        doc: Any = records if several else (records[0] if records else None)
        text = json.dumps(doc, indent=None if args.json == "-" else 2)
        if args.json == "-":
            print(text)
        else:
            with open(args.json, "w") as f:
                f.write(text + "\n")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
