"""twoview.Camera (every COLMAP model) and twoview.Pose."""
import pickle

import numpy as np
import pytest

import support  # noqa: F401  (finds the build tree's module when PYTHONPATH does not)
import twoview
from support import rotation

# Parameters per model: focal(s), principal point, then small distortion terms.
def params_of(model):
    extra = model.num_params - (4 if model.name.startswith(("OPENCV", "FULL", "PINHOLE", "FOV", "THIN")) else 3)
    focal = [500.0, 510.0] if model.num_params - extra == 4 else [500.0]
    return focal + [320.0, 240.0] + [0.01 * (i + 1) * (-1) ** i for i in range(extra)]


@pytest.mark.parametrize("model", twoview.camera_models(), ids=lambda m: m.name)
def test_every_model_projects_and_unprojects(model):
    cam = twoview.Camera(model.name, 640, 480, params_of(model))
    assert cam.model == model.name and cam.params.shape == (model.num_params,)
    assert len(cam.param_names) == model.num_params
    rng = np.random.default_rng(0)
    X = np.column_stack([rng.uniform(-0.5, 0.5, 50), rng.uniform(-0.4, 0.4, 50), rng.uniform(1, 3, 50)])
    px = cam.project(X)
    rays = cam.unproject(px)
    assert np.allclose(rays, X / np.linalg.norm(X, axis=1, keepdims=True), atol=1e-6)
    assert np.allclose(cam.normalized_to_pixel(cam.pixel_to_normalized(px)), px, atol=1e-5)
    # COLMAP's line form round-trips exactly (pixel centres converted both ways)
    again = twoview.Camera.from_colmap(cam.to_colmap_line())
    assert again == cam
    assert pickle.loads(pickle.dumps(cam)) == cam
    assert repr(cam).startswith(f"Camera('{model.name}', 640, 480")


def test_pinhole_from_k_and_strings():
    K = np.array([[500.0, 0, 320], [0, 510, 240], [0, 0, 1]])
    cam = twoview.Camera.from_K(K, 640, 480)
    assert cam.model == "PINHOLE" and np.array_equal(cam.K, K) and np.array_equal(np.asarray(cam), K)
    assert np.allclose(cam.project(np.array([[0.0, 0, 1]])), [[320, 240]])
    line = twoview.Camera.from_colmap("1 PINHOLE 640 480 500 510 320.5 240.5")
    assert line == cam and np.allclose(line.colmap_params, [500, 510, 320.5, 240.5])
    assert twoview.Camera.from_string("500,510,320,240").K[1, 1] == 510
    assert twoview.Camera.from_K(K).width == 0
    opencv = twoview.Camera("OPENCV", 640, 480, [500, 510, 320, 240, -0.1, 0.01, 0, 0])
    assert opencv.has_distortion and opencv.undistorted().model == "PINHOLE"
    assert opencv.scaled(0.5).width == 320


def test_camera_errors():
    with pytest.raises(ValueError, match="model"):
        twoview.Camera("FISHEYE9", 640, 480, [1, 2, 3])
    with pytest.raises(ValueError, match="params: OPENCV takes 8 parameters"):
        twoview.Camera("OPENCV", 640, 480, [500, 500, 320, 240])
    with pytest.raises(ValueError, match="K has a skew"):
        twoview.Camera.from_K([[500, 1, 320], [0, 500, 240], [0, 0, 1]])
    with pytest.raises(ValueError, match=r"K: expected shape \(3, 3\)"):
        twoview.Camera.from_K(np.eye(4))
    with pytest.raises(ValueError, match="X: expected shape"):
        twoview.Camera.from_K(np.eye(3)).project(np.ones((4, 2)))
    with pytest.raises(ValueError):
        twoview.Camera.from_colmap("PINHOLE 640 480 500")


def test_pose_algebra_and_conversions():
    R = rotation([0, 1, 0.2], 10)
    a = twoview.Pose(R, [0.1, 0.2, 0.3])
    assert np.array_equal(a.R, R) and np.array_equal(a.t, [0.1, 0.2, 0.3])
    T = a.matrix
    assert T.shape == (4, 4) and np.array_equal(np.asarray(a), T)
    assert np.allclose((a @ a.inverse()).matrix, np.eye(4), atol=1e-12)
    assert np.allclose(a.compose(a).matrix, T @ T)
    assert twoview.Pose.from_matrix(T) == a and twoview.Pose.from_matrix(T[:3]) == a
    X = np.array([[1.0, 2, 3]])
    assert np.allclose(a.transform(X), X @ R.T + a.t)
    assert a.rotation_deg == pytest.approx(10)
    assert np.linalg.norm(a.normalized().t) == pytest.approx(1)
    assert pickle.loads(pickle.dumps(a)) == a
    assert "rotation=10 deg" in repr(a)
    assert twoview.Pose.identity().rotation_deg == 0


def test_pose_errors(tmp_path):
    with pytest.raises(ValueError, match="R: not a rotation"):
        twoview.Pose(np.ones((3, 3)), [0, 0, 1])
    with pytest.raises(ValueError, match="t: expected an array of 3"):
        twoview.Pose(np.eye(3), [0, 1])
    with pytest.raises(ValueError, match="last row"):
        twoview.Pose.from_matrix(np.ones((4, 4)))
    with pytest.raises(ValueError, match="translation is zero"):
        twoview.Pose(np.eye(3), [0, 0, 0]).normalized()
    with pytest.raises(ValueError, match="missing.txt"):
        twoview.Pose.read(tmp_path / "missing.txt")


def test_camera_files_attributes_and_quaternion(tmp_path):
    cam = twoview.Camera("OPENCV", 640, 480, [500, 510, 320, 240, -0.1, 0.01, 0.001, 0.002])
    assert (cam.fx, cam.fy, cam.cx, cam.cy, cam.width, cam.height) == (500, 510, 320, 240, 640, 480)
    assert np.array_equal(cam.distortion, [-0.1, 0.01, 0.001, 0.002]) and cam.mean_focal == 505
    cam.validate()
    path = tmp_path / "cameras.txt"
    twoview.Camera.write_colmap_cameras(path, {1: cam, 7: twoview.Camera.from_K(np.eye(3) * 400 + np.diag([0, 0, -399]), 8, 6)})
    read = twoview.Camera.read_colmap_cameras(path)
    assert set(read) == {1, 7} and read[1] == cam and read[7].fx == 400
    (tmp_path / "K.txt").write_text("500 0 320\n0 510 240\n0 0 1\n")
    assert twoview.Camera.read(tmp_path / "K.txt").fy == 510
    q = twoview.Pose(rotation([0, 0, 1], 90), [0, 0, 1]).quaternion
    assert np.allclose(q, [np.sqrt(0.5), 0, 0, np.sqrt(0.5)])
