"""Tests of the ldcorrect package over libld_c (ctypes)."""
from __future__ import annotations

import gc
import json
import math
import os
import subprocess
import sys
import threading

import numpy as np
import pytest

from conftest import render

PACKAGE_ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")


# ---- version, parameters ---------------------------------------------------------------------

def test_version(ld):
    major, minor, patch = ld.version_info()
    assert ld.version() == "%d.%d.%d" % (major, minor, patch)
    assert major == ld._capi.ABI_MAJOR


def test_params_defaults_are_the_papers(ld):
    p = ld.Params()
    assert (p.canny_sigma, p.canny_low, p.canny_high) == (2.0, 0.7, 0.8)
    assert (p.max_distance, p.max_angle, p.max_lines) == (3.0, 2.0, 30)
    assert (p.angle_step, p.distance_step) == (0.1, 1.0)
    assert (p.p_min, p.p_max, p.p_step, p.min_length) == (0.0, 3.0, 0.1, 5)
    assert (p.min_angle_sep, p.min_distance_sep, p.fast_search) == (2.0, 20.0, True)
    assert (p.refine_method, p.model, p.extend_strong_lenses) == (ld.REFINE_NEWTON, ld.MODEL_K1, True)
    assert (p.subpixel_edges, p.refine_tolerance, p.reduce_large_images) == (True, 1e-8, True)
    assert ld.Params(p_max=2.0).p_max == 2.0
    assert ld.Params(p_max=2.0) != p


def test_params_cover_every_parameter_of_the_library(ld):
    # The library's table of parameters (ld_param_describe) against the binding: every field has
    # its name in ldcorrect.Params and in the ctypes mirror of ld_params, at the library's offset,
    # with the library's type and default; ldcorrect's command line has its option.
    import ctypes
    from ldcorrect.__main__ import _param_options

    infos = ld.param_info()
    assert len(infos) == len({i.name for i in infos}) >= 24
    defaults = ld.Params()
    fields = dict(ld._capi.Params._fields_)
    options = {field: opt for opt, field, _ in _param_options()}
    for info in infos:
        assert info.name in defaults.as_dict(), "ldcorrect.Params lacks %s" % info.name
        assert info.name in fields, "ldcorrect._capi.Params lacks %s" % info.name
        assert getattr(ld._capi.Params, info.name).offset == info.offset, info.name
        assert fields[info.name] is (ctypes.c_double if info.type == "double" else ctypes.c_int), info.name
        assert getattr(defaults, info.name) == info.default, info.name
        assert options[info.name] == "--" + info.cli_flag
        assert info.stage in ("edges", "hough", "refinement") and info.help
        if info.type == "enum":
            enum_type = {"refine_method": ld.RefineMethod, "model": ld.ModelKind}[info.name]
            assert tuple(m.label for m in enum_type) == info.choices
    # ...and the binding has no field the library does not know
    assert set(fields) - {"struct_size"} == {i.name for i in infos}
    end = max(i.offset + ctypes.sizeof(fields[i.name]) for i in infos)
    assert 0 <= ctypes.sizeof(ld._capi.Params) - end < 8
    p = ld.Params(subpixel_edges=False, refine_tolerance=1e-9)
    assert (p.subpixel_edges, p.refine_tolerance) == (False, 1e-9)
    with pytest.raises(TypeError, match="subpixel_edges must be True or False"):
        ld.Params(subpixel_edges=2)
    p = ld.Params(extend_strong_lenses=False)
    assert p.extend_strong_lenses is False and p._to_c().extend_strong_lenses == 0
    with pytest.raises(TypeError, match="extend_strong_lenses must be True or False"):
        ld.Params(extend_strong_lenses=2)
    with pytest.raises(ld.OutOfRangeError, match="params->refine_tolerance"):
        ld.estimate(render(0.0, (64, 48)), refine_tolerance=-1.0)


def test_params_reject_unknown_names(ld):
    with pytest.raises(AttributeError, match="no parameter 'pmax'"):
        ld.Params(pmax=2.0)
    with pytest.raises(TypeError, match="max_lines must be an integer"):
        ld.estimate(render(0.0, (64, 48)), max_lines=2.5)


# ---- estimation ------------------------------------------------------------------------------

@pytest.mark.parametrize("p", [0.0, 0.5, 1.0, 2.0])
def test_estimate_recovers_p(ld, p):
    img = render(p, (320, 240), seed=1)
    # the paper's one-parameter model: by default a strong lens (p >= 0.67) may also get k2 and
    # the centre where the held-out lines prefer them, as they may by chance on this exact render
    r = ld.estimate(img, extend_strong_lenses=False)
    assert abs(r.model.p - p) < 0.05
    assert r.report.lines_found
    assert r.model.cx == (320 - 1) / 2 and r.model.cy == (240 - 1) / 2
    assert r.model.k2 == 0.0
    assert r.report.p == r.model.p and r.report.k1 == r.model.k1
    # how far to trust it: a clean synthetic scene is reliable, with a true error inside 3 p_std
    # (or within the grid's own resolution for p = 0, which the search range's end can clamp)
    assert r.report.p_std > 0 and r.report.corner_px > 0
    assert abs(r.model.p - p) <= max(3 * r.report.p_std, 0.01)
    assert r.report.refined_by == "newton" and r.report.fitted_model == "k1"
    assert r.report.uncertainty == {"p_std": r.report.p_std, "kappa_std": r.report.kappa_std,
                                    "corner_px": r.report.corner_px, "image_px": r.report.image_px}
    assert 0 < r.report.image_px < r.report.corner_px
    assert r.report.p_searched_min <= r.report.p0 <= r.report.p_searched_max


def test_unreliable_estimate_says_why(ld):
    # the scene blanked outside a small disc about the centre: its lines say little about the borders
    img = render(1.0, (320, 240), seed=1).copy()
    yy, xx = np.mgrid[0:240, 0:320]
    img[np.hypot(xx - 159.5, yy - 119.5) > 0.35 * np.hypot(159.5, 119.5)] = 128
    try:
        r = ld.estimate(img)
    except ld.NoLinesError:
        return  # nothing claimed: as good an answer
    assert not r.report.reliable
    assert any(w.startswith("unreliable: the lines lie near the centre") for w in r.warnings)


def test_result_contents(ld, scene_p1):
    r = ld.estimate(scene_p1, extend_strong_lenses=False)  # r_max about the image centre
    rep = r.report
    assert (rep.width, rep.height) == (320, 240)
    assert rep.num_lines == len(r.lines) > 0
    assert rep.num_points == sum(len(l.points) for l in r.lines)
    assert rep.num_edge_points >= rep.num_points
    assert rep.error <= rep.error0 + 1e-12
    assert rep.time_total_ms > 0
    assert math.isclose(rep.r_max, math.hypot(159.5, 119.5))
    assert r.p_values.shape == r.scores.shape == (31,)
    np.testing.assert_allclose(r.p_values, np.arange(31) * 0.1, atol=1e-9)
    # the default coarse-to-fine search leaves the values it did not visit NaN (this small image
    # has too few edge points for a coarse pass: every value is scored)
    scored = np.isfinite(r.scores)
    assert 5 <= scored.sum() <= 31 and np.all(r.scores[scored] > 0)
    assert abs(r.p_values[np.nanargmax(r.scores)] - rep.p0) < 1e-9
    full = ld.estimate(scene_p1, ld.Params(fast_search=False))
    assert np.all(np.isfinite(full.scores))
    np.testing.assert_array_equal(full.scores[scored], r.scores[scored])
    for line in r.lines:
        assert 0.0 <= line.angle < math.pi
        assert line.points.dtype == np.float32 and line.points.shape[1] == 2
        assert line.points.shape[0] >= 5
    assert isinstance(r.warnings, list)
    assert "Result(p=" in repr(r)


def test_result_arrays_are_views_that_keep_the_result_alive(ld, scene_p1):
    r = ld.estimate(scene_p1)
    points = r.lines[0].points
    scores = r.scores
    expected = points.copy()
    assert not points.flags.owndata and not points.flags.writeable
    assert not scores.flags.writeable
    with pytest.raises(ValueError):
        points[0, 0] = 1.0
    del r
    gc.collect()
    # the handle must still be alive: reading its memory gives the same values
    np.testing.assert_array_equal(points, expected)
    assert np.isfinite(scores).sum() >= 5 and np.all(np.isnan(scores) | (scores > 0))


def test_points_lie_on_their_lines_after_correction(ld, scene_p1):
    r = ld.estimate(scene_p1)
    for line in r.lines:
        corrected = r.model.undistort_points(line.points)
        d = np.cos(line.angle) * corrected[:, 0] + np.sin(line.angle) * corrected[:, 1] + line.distance
        assert np.sqrt(np.mean(d ** 2)) < 1.0


def test_every_format_and_stride_gives_the_same_estimate(ld):
    gray = render(0.8, (240, 180), seed=2)
    ref = ld.estimate(gray, p_max=1.5)
    bgr = np.repeat(gray[:, :, None], 3, axis=2)
    bgra = np.concatenate([bgr, np.full(gray.shape + (1,), 255, np.uint8)], axis=2)
    wide = np.zeros((180, 260), np.uint8)
    wide[:, 7:247] = gray
    variants = {
        "gray (H,W,1)": gray[:, :, None],
        "bgr": bgr,
        "bgra": bgra,
        "uint16": gray.astype(np.uint16) * 257,
        "float32": gray.astype(np.float32) / 255,
        "crop with row stride (no copy)": wide[:, 7:247],
        "fortran order (copied)": np.asfortranarray(gray),
        "every other column of a wider image (copied)": np.repeat(gray, 2, axis=1)[:, ::2],
    }
    for name, img in variants.items():
        r = ld.estimate(img, p_max=1.5)
        assert abs(r.model.p - ref.model.p) < 2e-3, name
        assert abs(r.report.num_lines - ref.report.num_lines) <= 2, name
    # gray views of the same bytes give exactly the same result
    for img in (gray[:, :, None], wide[:, 7:247], np.asfortranarray(gray)):
        r = ld.estimate(img, p_max=1.5)
        assert r.model.k1 == ref.model.k1 and r.report.num_points == ref.report.num_points


def test_exhaustive_search_and_overrides(ld, scene_p1):
    r = ld.estimate(scene_p1, ld.Params(fast_search=False), p_max=2.0)
    assert r.p_values.shape == (21,)
    assert np.all(np.isfinite(r.scores))
    assert abs(r.model.p - 1.0) < 0.05
    fast = ld.estimate(scene_p1, p_max=2.0)
    assert fast.report.p0 == r.report.p0 and fast.model.k1 == r.model.k1


# ---- errors ----------------------------------------------------------------------------------

def test_no_lines_is_its_own_exception(ld):
    flat = np.full((120, 160), 90, np.uint8)
    with pytest.raises(ld.NoLinesError) as e:
        ld.estimate(flat)
    assert e.value.status == ld.Status.NO_LINES
    assert "no lines found" in e.value.message
    assert str(e.value).startswith("NO_LINES: ld_estimate: no lines found")


@pytest.mark.parametrize("name,value,error,fragment", [
    ("canny_sigma", float("nan"), "InvalidArgumentError", "params->canny_sigma"),
    ("canny_high", 1.0, "OutOfRangeError", "params->canny_high"),
    ("max_distance", float("inf"), "InvalidArgumentError", "params->max_distance"),
    ("p_min", -0.6, "OutOfRangeError", "params->p_min"),
    ("p_max", -0.2, "InvalidArgumentError", "params->p_max"),
    ("p_step", 0.0, "OutOfRangeError", "params->p_step"),
    ("max_lines", 0, "OutOfRangeError", "params->max_lines"),
    ("min_length", 1, "OutOfRangeError", "params->min_length"),
    ("refine_method", 7, "OutOfRangeError", "params->refine_method"),
])
def test_bad_parameters_raise_naming_them(ld, name, value, error, fragment):
    img = render(0.0, (64, 48))
    with pytest.raises(getattr(ld, error)) as e:
        ld.estimate(img, **{name: value})
    assert fragment in e.value.message
    assert isinstance(e.value, ld.LdError)


def test_bad_images(ld):
    with pytest.raises(ld.BadSizeError, match="8x8"):
        ld.estimate(np.zeros((4, 4), np.uint8))
    with pytest.raises(ld.BadSizeError, match="image->width must be > 0"):
        ld.estimate(np.zeros((10, 0), np.uint8))
    with pytest.raises(ld.UnsupportedFormatError, match="image->channels"):
        ld.estimate(np.zeros((32, 32, 2), np.uint8))
    with pytest.raises(ld.UnsupportedFormatError, match="dtype float64"):
        ld.estimate(np.zeros((32, 32)))
    with pytest.raises(ld.BadSizeError, match=r"shape \(H, W\)"):
        ld.estimate(np.zeros((3, 32, 32, 1), np.uint8))
    bad = np.ones((32, 32), np.float32)
    bad[3, 3] = np.nan
    with pytest.raises(ld.InvalidArgumentError, match="NaN"):
        ld.estimate(bad)


def test_errors_subclass_builtin_categories(ld):
    assert issubclass(ld.InvalidArgumentError, ValueError)
    assert issubclass(ld.UnsupportedFormatError, TypeError)
    assert issubclass(ld.OutOfMemoryError, MemoryError)
    e = ld.LdError(99, "x")
    assert e.status == 99 and "status 99" in str(e)


# ---- undistortion ----------------------------------------------------------------------------

def test_undistort_straightens_and_matches_the_undistorter(ld, scene_p1):
    model = ld.Model.from_p(1.0, 320, 240)
    fixed = ld.undistort(scene_p1, model)
    assert fixed.shape == scene_p1.shape and fixed.dtype == np.uint8
    # the corrected image of the scene is the undistorted scene
    straight = render(0.0, (320, 240), seed=1)
    inner = (slice(40, 200), slice(50, 270))
    assert np.mean(np.abs(fixed[inner].astype(int) - straight[inner].astype(int))) < 6
    with ld.Undistorter(model, 320, 240) as u:
        assert u.input_size == (320, 240) and u.output_size == (320, 240)
        np.testing.assert_array_equal(u(scene_p1), fixed)
        out = np.empty_like(scene_p1)
        assert u(scene_p1, out=out) is out
        np.testing.assert_array_equal(out, fixed)
    with pytest.raises(ValueError, match="closed"):
        u(scene_p1)


def test_undistort_options_and_in_place(ld, scene_p1):
    model = ld.Model.from_p(1.0, 320, 240)
    small = ld.undistort(scene_p1, model, alpha=0.0, output_size=(160, 120), interpolation="cubic")
    assert small.shape == (120, 160)
    bgr = np.repeat(scene_p1[:, :, None], 3, axis=2)
    colour = ld.undistort(bgr, model, alpha=1.0, border_value=7)
    assert colour.shape == (240, 320, 3)
    # alpha = 1 shows all of the input: the corrected barrel image is a pincushion that reaches the
    # corners of the output, leaving border at the middle of its sides
    assert list(colour[120, 0]) == [7, 7, 7] and list(colour[0, 160]) == [7, 7, 7]
    assert colour[0, 0, 0] != 7
    img = scene_p1.copy()
    ref = ld.undistort(img, model)
    assert ld.undistort(img, model, out=img) is img
    np.testing.assert_array_equal(img, ref)


def test_undistort_errors(ld, scene_p1):
    model = ld.Model.from_p(1.0, 320, 240)
    with pytest.raises(ld.BadSizeError, match="dst is 100 x 100 but the output is 320 x 240"):
        ld.undistort(scene_p1, model, out=np.zeros((100, 100), np.uint8))
    with pytest.raises(ld.UnsupportedFormatError, match="format of src"):
        ld.undistort(scene_p1, model, out=np.zeros((240, 320, 3), np.uint8))
    with pytest.raises(ValueError, match="packed rows"):
        ld.undistort(scene_p1, model, out=np.zeros((240, 640), np.uint8)[:, ::2])
    with pytest.raises(ld.OutOfRangeError, match="options->alpha"):
        ld.undistort(scene_p1, model, alpha=3.0)
    with pytest.raises(ValueError, match="interpolation"):
        ld.undistort(scene_p1, model, interpolation="bicubic")
    with pytest.raises(ld.InvalidArgumentError, match="one-to-one"):
        ld.undistort(scene_p1, ld.Model(k1=1e-3, k2=0.0, cx=160, cy=120))
    with pytest.raises(ld.InvalidArgumentError, match="model->cx"):
        ld.Undistorter(ld.Model(k1=0.0, k2=0.0, cx=float("nan"), cy=1.0), 320, 240)
    with pytest.raises(ld.BadSizeError, match="src is 160 x 120 but the undistorter was made for 320 x 240"):
        ld.Undistorter(model, 320, 240)(scene_p1[:120, :160])


# ---- points and models -----------------------------------------------------------------------

def test_points_round_trip(ld):
    model = ld.Model.from_p(1.5, 640, 480)
    assert model.p == 1.5 and model.k1 < 0
    pts = np.array([[0.0, 0.0], [639.0, 479.0], [320.0, 10.0], [319.5, 239.5]])
    u = ld.undistort_points(model, pts)
    assert u.shape == (4, 2)
    np.testing.assert_allclose(u[3], [319.5, 239.5])
    back = model.distort_points(u)
    np.testing.assert_allclose(back, pts, atol=1e-9)
    # lists, single points, in place
    assert ld.undistort_points(model, [100.0, 100.0]).shape == (1, 2)
    buf = pts.copy()
    assert ld.undistort_points(model, buf, out=buf) is buf
    np.testing.assert_allclose(buf, u)
    with pytest.raises(ValueError, match=r"shape \(N, 2\)"):
        ld.undistort_points(model, np.zeros((3, 3)))
    with pytest.raises(ld.OutOfRangeError, match="p must be > -0.5"):
        ld.Model.from_p(-0.5, 640, 480)


# ---- threads ---------------------------------------------------------------------------------

def test_threads_give_the_serial_results(ld):
    images = [render(0.3 * i, (200, 150), seed=i) for i in range(4)]
    serial = [ld.estimate(img, p_max=1.5) for img in images]
    parallel = [None] * len(images)

    def run(i):
        parallel[i] = ld.estimate(images[i], p_max=1.5)

    threads = [threading.Thread(target=run, args=(i,)) for i in range(len(images))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for s, p in zip(serial, parallel):
        assert p.model == s.model
        np.testing.assert_array_equal(p.scores, s.scores)
        assert p.report.num_points == s.report.num_points


# ---- PGM/PPM and the command line ------------------------------------------------------------

def test_pnm_round_trip(ld, tmp_path):
    gray = render(0.5, (64, 48))
    bgr = np.stack([gray, gray // 2, 255 - gray], axis=2)
    g16 = gray.astype(np.uint16) * 257 + 1
    for name, img in (("g.pgm", gray), ("c.ppm", bgr), ("g16.pgm", g16)):
        ld.write_pnm(tmp_path / name, img)
        np.testing.assert_array_equal(ld.read_pnm(tmp_path / name), img)
    (tmp_path / "ascii.pgm").write_bytes(b"P2\n# comment\n3 2\n255\n0 1 2\n3 4 5\n")
    np.testing.assert_array_equal(ld.read_pnm(tmp_path / "ascii.pgm"), [[0, 1, 2], [3, 4, 5]])
    (tmp_path / "bad.pgm").write_bytes(b"P5\n10 10\n255\n123")
    with pytest.raises(ValueError, match="truncated"):
        ld.read_pnm(tmp_path / "bad.pgm")


def _cli(*args, cwd=None):
    env = dict(os.environ)
    if not env.get("LDCORRECT_TEST_INSTALLED"):  # else: the installed package, as the tests import it
        env["PYTHONPATH"] = PACKAGE_ROOT + os.pathsep + env.get("PYTHONPATH", "")
    return subprocess.run([sys.executable, "-m", "ldcorrect", *map(str, args)], capture_output=True, text=True,
                          env=env, cwd=cwd, timeout=300)


def test_cli_end_to_end(ld, tmp_path, scene_p1):
    src = tmp_path / "scene.pgm"
    ld.write_pnm(src, scene_p1)
    out = tmp_path / "fixed.pgm"
    run = _cli(src, "-o", out, "--json", "-", "--p-max", "2.0")
    assert run.returncode == 0, run.stderr
    doc = json.loads(run.stdout)
    assert doc["width"] == 320 and doc["height"] == 240
    assert abs(doc["model"]["p"] - 1.0) < 0.05
    for key in ("k1", "cx", "cy"):
        assert isinstance(doc["model"][key], float)
    for key in ("p0", "error0", "error", "num_lines", "num_points"):
        assert key in doc
    assert set(doc["timings_ms"]) == {"edges", "hough", "refine", "undistort", "total"}
    fixed = ld.read_pnm(out)
    assert fixed.shape == (240, 320)


def test_cli_failures_are_one_line_and_do_not_stop_the_others(ld, tmp_path, scene_p1):
    good = tmp_path / "good.pgm"
    ld.write_pnm(good, scene_p1)
    flat = tmp_path / "flat.pgm"
    ld.write_pnm(flat, np.full((60, 80), 100, np.uint8))
    outdir = tmp_path / "out"
    run = _cli(tmp_path / "missing.pgm", flat, good, "-o", outdir, "--json", "-")
    assert run.returncode == 1
    errors = run.stderr.strip().splitlines()
    assert len(errors) == 2
    assert "missing.pgm" in errors[0]
    assert "flat.pgm" in errors[1] and "no lines found" in errors[1]
    docs = json.loads(run.stdout)
    assert [d["image"] for d in docs] == [str(good)]
    assert (outdir / "good.pgm").exists()
    bad = _cli(good, "--p-step", "0")
    assert bad.returncode == 1 and "params->p_step" in bad.stderr
    usage = _cli()
    assert usage.returncode == 2
    helptext = _cli("--help")
    assert helptext.returncode == 0 and "--canny-sigma" in helptext.stdout and "--min-distance-sep" in helptext.stdout


def test_the_python_example_of_the_documentation_runs(ld, tmp_path, scene_p1, monkeypatch):
    doc = os.path.join(PACKAGE_ROOT, "..", "..", "doc", "capi.md")
    if not os.path.exists(doc):
        pytest.skip("doc/capi.md is not beside the package")
    text = open(doc).read()
    start = text.index("```python\n") + len("```python\n")
    code = text[start:text.index("```", start)]
    ld.write_pnm(tmp_path / "photo.pgm", scene_p1)
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "doc/capi.md", "exec"), {"__name__": "doc_example"})
    assert ld.read_pnm(tmp_path / "fixed.pgm").shape == scene_p1.shape
