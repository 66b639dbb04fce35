"""ldcorrect beyond a single estimate: parameters by name, argument checking, ownership of the
result handles (no leak), joint estimates, model files, OpenCV's camera models."""
from __future__ import annotations

import gc
import os
import subprocess
import weakref

import numpy as np
import pytest

from conftest import render


# ---- enumerations by name or value ----------------------------------------------------------

@pytest.mark.parametrize("value,expected", [
    ("newton", 0), ("ceres", 1), ("both", 2), ("CERES", 1), (1, 1), ("Both", 2),
])
def test_refine_method_by_name_or_value(ld, value, expected):
    p = ld.Params(refine_method=value)
    assert p.refine_method == expected and isinstance(p.refine_method, ld.RefineMethod)
    assert p._to_c().refine_method == expected


@pytest.mark.parametrize("value,expected", [
    ("k1", 0), ("k1-center", 1), ("k1k2-center", 2), ("k1k2", 3), ("k1_center", 1), (2, 2),
])
def test_model_kind_by_name_or_value(ld, value, expected):
    assert ld.Params(model=value).model == expected


def test_estimate_with_ceres_and_extended_models(ld, scene_p1):
    newton = ld.estimate(scene_p1, p_max=2.0)
    try:
        ceres = ld.estimate(scene_p1, p_max=2.0, refine_method="ceres")
    except ld.NotImplementedInBuildError:
        pytest.skip("this libld_c is built without Ceres")
    assert abs(ceres.model.p - newton.model.p) < 1e-3
    both = ld.estimate(scene_p1, ld.Params(refine_method=ld.RefineMethod.BOTH, p_max=2.0))
    assert abs(both.model.p - newton.model.p) < 1e-3
    centre = ld.estimate(scene_p1, p_max=2.0, model="k1-center")
    assert abs(centre.model.cx - 159.5) < 10 and abs(centre.model.cy - 119.5) < 10
    k2 = ld.estimate(scene_p1, p_max=2.0, refine_method="ceres", model="k1k2-center")
    assert abs(k2.model.p - 1.0) < 0.1


@pytest.mark.parametrize("name,value,error,fragment", [
    ("refine_method", "gauss", ValueError, "'newton', 'ceres', 'both'"),
    ("model", "k2", ValueError, "'k1', 'k1-center', 'k1k2-center', 'k1k2'"),
    ("refine_method", 1.0, TypeError, "or an int"),
    ("p_max", "2", TypeError, "p_max must be a number"),
    ("p_max", None, TypeError, "p_max must be a number"),
    ("max_lines", 2.5, TypeError, "max_lines must be an integer"),
    ("max_lines", 2 ** 40, ValueError, "C int"),
    ("fast_search", "yes", TypeError, "fast_search must be True or False"),
    ("extend_strong_lenses", -1, TypeError, "extend_strong_lenses must be True or False"),
])
def test_bad_parameter_values_are_clear_python_errors(ld, name, value, error, fragment):
    with pytest.raises(error, match=fragment):
        ld.Params(**{name: value})
    with pytest.raises(error, match=fragment):
        ld.estimate(render(0.0, (64, 48)), **{name: value})


def test_unknown_parameter_names(ld):
    with pytest.raises(TypeError, match=r"estimate\(\) got an unknown parameter 'pmax' \(did you mean 'p_max'\?\)"):
        ld.estimate(render(0.0, (64, 48)), pmax=2.0)
    with pytest.raises(AttributeError, match="did you mean 'canny_sigma'"):
        ld.Params().canny_sigm = 1.0
    with pytest.raises(TypeError, match="params must be an ldcorrect.Params"):
        ld.estimate(render(0.0, (64, 48)), {"p_max": 2.0})


# ---- bad arguments ---------------------------------------------------------------------------

def test_bad_models_are_type_errors(ld, scene_p1):
    for call in (lambda: ld.undistort(scene_p1, None),
                 lambda: ld.undistort(scene_p1, {"k1": 0.0}),
                 lambda: ld.Undistorter(None, 320, 240),
                 lambda: ld.undistort_points(None, [[1.0, 2.0]]),
                 lambda: ld.export_opencv("model", (320, 240))):
        with pytest.raises(TypeError, match="model must be an ldcorrect.Model"):
            call()
    model = ld.Model.from_p(1.0, 320, 240)
    with pytest.raises(TypeError, match="model.k1 must be a number"):
        ld.undistort(scene_p1, ld.Model(k1="x", k2=0.0, cx=1.0, cy=1.0))
    with pytest.raises(TypeError, match=r"\(width, height\) pair of ints"):
        ld.Undistorter(model, 320.5, 240)
    with pytest.raises(TypeError, match="output_size must be a"):
        ld.undistort(scene_p1, model, output_size=100)
    with pytest.raises(TypeError, match="alpha must be a number"):
        ld.undistort(scene_p1, model, alpha="0")


def test_bad_images_are_clear(ld, scene_p1):
    model = ld.Model.from_p(1.0, 320, 240)
    with pytest.raises(TypeError, match="image must be a numpy array, got NoneType"):
        ld.estimate(None)
    with pytest.raises(TypeError, match="image must be a numpy array, got NoneType"):
        ld.undistort(None, model)
    with pytest.raises(ld.UnsupportedFormatError, match="dtype int64"):
        ld.estimate([[1, 2], [3, 4]])
    with pytest.raises(ld.UnsupportedFormatError, match="dtype bool"):
        ld.estimate(np.zeros((32, 32), bool))
    with pytest.raises(ld.UnsupportedFormatError, match="channels must be 1 .* shape \\(32, 32, 2\\)"):
        ld.undistort(np.zeros((32, 32, 2), np.uint8), model)
    with pytest.raises(ld.BadSizeError, match=r"shape \(H, W\) or \(H, W, C\), got \(32,\)"):
        ld.estimate(np.zeros(32, np.uint8))
    with pytest.raises(TypeError, match="out must be a numpy array"):
        ld.undistort(scene_p1, model, out=[[0]])
    with pytest.raises(ld.UnsupportedFormatError, match="out has dtype float64"):
        ld.undistort(scene_p1, model, out=np.zeros((240, 320)))
    with pytest.raises(ValueError, match="out is read-only"):
        ro = np.zeros_like(scene_p1)
        ro.flags.writeable = False
        ld.undistort(scene_p1, model, out=ro)
    # layouts the library cannot take are copied on input: same results
    ref = ld.undistort(scene_p1, model)
    flipped = np.ascontiguousarray(scene_p1[::-1])
    np.testing.assert_array_equal(ld.undistort(flipped[::-1], model), ref)       # negative row stride
    ref16 = ld.undistort(scene_p1.astype(np.uint16), model)
    np.testing.assert_array_equal(ld.undistort(scene_p1.astype(">u2"), model), ref16)   # byte-swapped
    np.testing.assert_array_equal(ld.undistort(np.asfortranarray(scene_p1), model), ref)
    raw = np.zeros(320 * 240 * 2 + 1, np.uint8)[1:].view(np.uint16).reshape(240, 320)  # misaligned
    raw[...] = scene_p1
    np.testing.assert_array_equal(ld.undistort(raw, model), ref16)
    with pytest.raises(TypeError, match=r"points must be an \(N, 2\) array of numbers"):
        ld.undistort_points(model, [["a", "b"]])
    with pytest.raises(TypeError, match="points must be"):
        ld.distort_points(model, None)


# ---- ownership: a result's handle lives exactly as long as something uses it ----------------

def test_result_handle_is_released_without_the_garbage_collector(ld, scene_p1):
    gc.disable()
    try:
        r = ld.estimate(scene_p1)
        handle = weakref.ref(r._handle)
        points, scores = r.lines[0].points, r.scores
        expected = points.copy()
        del r
        assert handle() is not None  # the arrays still view its memory
        np.testing.assert_array_equal(points, expected)
        del points
        assert handle() is not None
        del scores
        assert handle() is None      # released by reference counting alone: no cycle
        j = ld.estimate_joint([scene_p1, scene_p1])
        handle = weakref.ref(j._handle)
        first = j.images[0]
        del j
        assert handle() is not None
        del first
        assert handle() is None
    finally:
        gc.enable()


def _rss_kb():
    try:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * 4
    except OSError:
        return None


def test_soak_1000_estimates_keep_memory_flat(ld):
    """1000 estimates and corrections of a small image: resident memory within 5 MB of what it
    was after the first ten (each leaked result would hold its lines, points and scores)."""
    if _rss_kb() is None:
        pytest.skip("no /proc/self/statm: resident memory unknown")
    img = render(0.6, (240, 180), seed=3)
    out = np.empty_like(img)
    base, peak = None, 0
    for i in range(1000):
        r = ld.estimate(img, p_max=1.5)
        assert len(r.lines[0].points) > 0
        ld.undistort(img, r.model, out=out)
        with ld.Undistorter(r.model, 240, 180) as u:
            u(img, out=out)
        now = _rss_kb()
        if i == 9:
            base = now
        peak = max(peak, now)
    assert (peak - base) / 1024.0 < 5.0, "resident memory grew by %.2f MB" % ((peak - base) / 1024.0)


# ---- joint estimates -------------------------------------------------------------------------

def test_joint_estimate(ld):
    a = render(1.0, (320, 240), seed=1)
    b = render(1.0, (320, 240), seed=5)
    single = ld.estimate(a, fast_search=False)
    one = ld.estimate_joint([a])
    assert abs(one.model.k1 - single.model.k1) <= 1e-9 * abs(single.model.k1)
    assert one.report.p0 == single.report.p0
    j = ld.estimate_joint((a, np.repeat(b[:, :, None], 3, axis=2)), p_max=2.0)
    assert isinstance(j, ld.JointResult) and isinstance(j, ld.Result)
    assert abs(j.model.p - 1.0) < 0.05
    assert len(j.images) == 2 and j.report.num_lines == len(j.lines) == len(j.line_images)
    assert set(j.line_images.tolist()) == {0, 1}
    assert sum(im.report.num_lines for im in j.images) == j.report.num_lines
    for k, im in enumerate(j.images):
        assert im.model == j.model and im.report.lines_found
        assert len(im.lines) == int(np.sum(j.line_images == k))
        assert im.scores.shape == j.scores.shape == (21,)
    np.testing.assert_allclose(j.scores, j.images[0].scores + j.images[1].scores, rtol=1e-9)
    assert "JointResult(p=" in repr(j)
    with pytest.raises(ld.BadSizeError, match=r"images\[1\] is 160 x 120 but images\[0\] is 320 x 240"):
        ld.estimate_joint([a, a[:120, :160]])
    # the extended models are fitted jointly too (a build without Ceres says it has none)
    try:
        jc = ld.estimate_joint([a, b], model="k1-center")
        assert jc.report.fitted_model in ("k1-center", "k1")
    except ld.NotImplementedInBuildError:
        pass
    with pytest.raises(ld.NoLinesError):
        ld.estimate_joint([np.full((60, 80), 7, np.uint8)] * 2)
    with pytest.raises(ld.BadSizeError, match="at least one image"):
        ld.estimate_joint([])
    with pytest.raises(TypeError, match="list or tuple"):
        ld.estimate_joint(a)
    with pytest.raises(ld.UnsupportedFormatError, match=r"images\[1\] has dtype float64"):
        ld.estimate_joint([a, a.astype(float)])
    with pytest.raises(TypeError, match=r"estimate_joint\(\) got an unknown parameter"):
        ld.estimate_joint([a], pmin=0)


# ---- model files -----------------------------------------------------------------------------

@pytest.mark.parametrize("name", ["m.yml", "m.yaml", "m.json", "m.xml", "m.json.gz"])
def test_model_files_round_trip(ld, tmp_path, name):
    m = ld.Model(k1=-3.2e-6, k2=1e-13, cx=160.25, cy=119.5)
    m.save(tmp_path / name, (320, 240))
    back, size = ld.Model.load(tmp_path / name, with_size=True)
    assert (back.k1, back.k2, back.cx, back.cy) == (m.k1, m.k2, m.cx, m.cy)
    assert size == (320, 240) and np.isfinite(back.p)
    m.save(str(tmp_path / name))
    back, size = ld.Model.load(str(tmp_path / name), with_size=True)
    assert size is None and np.isnan(back.p) and back.k1 == m.k1


def test_model_file_is_the_cxx_librarys(ld, tmp_path, scene_p1):
    r = ld.estimate(scene_p1)
    r.save_model(tmp_path / "model.yml")
    text = (tmp_path / "model.yml").read_text()
    assert text.startswith("%YAML:1.0") and "model:" in text and "k1:" in text and "image_width: 320" in text
    back = ld.Model.load(tmp_path / "model.yml")
    assert back.k1 == r.model.k1 and abs(back.p - r.model.p) < 1e-12
    # a model file that the C++ library (ld_correct --save-model) wrote
    ld_correct = os.environ.get("LD_CORRECT")
    if ld_correct:
        ld.write_pnm(tmp_path / "scene.pgm", scene_p1)
        run = subprocess.run([ld_correct, str(tmp_path / "scene.pgm"), "--save-model", str(tmp_path / "cxx.json")],
                             capture_output=True, text=True, timeout=300)
        assert run.returncode == 0, run.stderr
        cxx, size = ld.Model.load(tmp_path / "cxx.json", with_size=True)
        assert size == (320, 240) and abs(cxx.k1 - r.model.k1) <= 1e-9 * abs(r.model.k1)
        # and ld_correct reads the file written here
        run = subprocess.run([ld_correct, "--apply-model", str(tmp_path / "model.yml"), str(tmp_path / "scene.pgm"),
                              "-o", str(tmp_path / "out.pgm")], capture_output=True, text=True, timeout=300)
        assert run.returncode == 0, run.stderr


def test_model_file_errors(ld, tmp_path):
    m = ld.Model.from_p(1.0, 320, 240)
    with pytest.raises(ld.InvalidArgumentError, match="must end in .yml, .yaml, .json or .xml"):
        m.save(tmp_path / "model.txt")
    with pytest.raises(ld.InvalidArgumentError, match="cannot open"):
        m.save(tmp_path / "no" / "such" / "model.yml")
    with pytest.raises(FileNotFoundError):
        ld.Model.load(tmp_path / "missing.yml")
    (tmp_path / "other.json").write_text('{"something": 1}')
    with pytest.raises(ld.InvalidArgumentError, match='has no "model" entry'):
        ld.Model.load(tmp_path / "other.json")
    with pytest.raises(TypeError, match="path must be"):
        m.save(42)
    with pytest.raises(TypeError, match="image_size must be a"):
        m.save(tmp_path / "m.yml", 320)


# ---- OpenCV's camera models ------------------------------------------------------------------

def test_export_opencv(ld, tmp_path):
    m = ld.Model.from_p(0.5, 640, 480)
    cam = ld.export_opencv(m, (640, 480))
    assert cam.kind == "rational" and cam.dist_coeffs.shape == (1, 8) and cam.camera_matrix.shape == (3, 3)
    assert cam.camera_matrix[0, 2] == m.cx and cam.camera_matrix[1, 2] == m.cy and cam.camera_matrix[2, 2] == 1
    assert cam.max_error < 0.01 and cam.image_size == (640, 480) and cam.undistort_points_iterations > 0
    fish = ld.export_opencv(m, (640, 480), kind="fisheye")
    assert fish.dist_coeffs.shape == (1, 4) and fish.max_error < 0.01
    with pytest.raises(ValueError, match="kind must be 'rational' or 'fisheye'"):
        ld.export_opencv(m, (640, 480), kind="pinhole")
    with pytest.raises(ld.OutOfRangeError):
        ld.export_opencv(ld.Model(k1=1e-3, k2=0.0, cx=320, cy=240), (640, 480))
    ld.save_opencv_export(tmp_path / "camera.yml", m, (640, 480))
    text = (tmp_path / "camera.yml").read_text()
    assert "rational:" in text and "fisheye:" in text and "distortion_coefficients:" in text
    try:
        import cv2  # type: ignore
    except ImportError:
        return
    # the rational export's forward model gives back the distorted image points of the division model
    corrected = np.array([[100.0, 80.0], [500.0, 400.0], [320.0, 30.0]])
    distorted = m.distort_points(corrected)
    k = cam.camera_matrix
    normalised = np.column_stack([(corrected[:, 0] - k[0, 2]) / k[0, 0], (corrected[:, 1] - k[1, 2]) / k[1, 1],
                                  np.ones(3)])
    projected, _ = cv2.projectPoints(normalised, np.zeros(3), np.zeros(3), k, cam.dist_coeffs)
    np.testing.assert_allclose(projected.reshape(-1, 2), distorted, atol=0.02)


def test_library_path(ld):
    path = ld.library_path()
    assert "ld_c" in os.path.basename(path)
