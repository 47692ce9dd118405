#!/usr/bin/python3
"""Writes the DeMoN-layout HDF5 fixtures of tests/experiments/test_experiments_demon.cc.

Run from anywhere: /usr/bin/python3 tests/data/demon/make_fixtures.py (needs python3-h5py,
python3-lz4, python3-opencv, python3-numpy). Every field follows DeMoN's own documents:
  - group layout /<group>/frames/t0/v<k>/{image,depth,camera} and the reserved '.' groups:
    multivih5datareaderop/README.md, "HDF5 Data Format";
  - image: 1-D int8 array of WebP bytes, attribute format=b"webp" (dataset_tools/view_io.py,
    write_webp_image; lossless here so that the test can compare pixels);
  - depth: 1-D int8 array, an LZ4 block without size prefix of height*width float16 values,
    attributes format=b"lz4half", depth_metric=b"camera_z"|b"ray_length", extents=[h, w] int32
    (view_io.py, write_lz4half_depth; the reader calls LZ4_decompress_safe on the block);
  - camera: 17 float64 [fx fy skew cx cy r11 r21 r31 r12 r22 r32 r13 r23 r33 tx ty tz], R
    column-major, world-to-camera, attribute format=b"pinhole" (view_io.py, write_camera_params);
  - t0 attribute viewpoint_pairs (README: "two subsequent values describe a pair").
"""
import os

import cv2
import h5py
import lz4.block
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
W, H = 32, 24
K = dict(fx=28.0, fy=30.0, cx=16.0, cy=12.0)  # DeMoN's pixel convention (centres at +0.5)


def rot(axis, deg):
    v = np.zeros(3)
    v["xyz".index(axis)] = np.deg2rad(deg)
    return cv2.Rodrigues(v)[0]


# World-to-camera poses of the views (X_cam = R X + t).
POSES = {
    0: (rot("y", 10.0), np.array([0.1, 0.0, 0.0])),
    1: (rot("x", 5.0), np.array([0.5, -0.2, 0.3])),
    2: (rot("z", -8.0), np.array([-0.4, 0.1, 0.2])),
}


def image(seed):
    y, x = np.mgrid[0:H, 0:W]
    img = np.stack([(x * 8 + seed) % 256, (y * 10 + 3 * seed) % 256, ((x + y) * 5 + seed) % 256], -1)
    return img.astype(np.uint8)


def depth_values():
    # Multiples of 1/16 below 8: exact in float16. Two invalid (zero) pixels.
    y, x = np.mgrid[0:H, 0:W]
    d = (2.0 + x / 16.0 + y / 8.0).astype(np.float32)
    d[0, 0] = 0
    d[5, 7] = 0
    return d


def write_view(g, k, *, metric="camera_z", depth=None, image_format=b"webp", camera=None, extents=None,
               depth_bytes=None):
    v = g.create_group("v%d" % k)
    ok, webp = cv2.imencode(".webp", image(k)[:, :, ::-1], [cv2.IMWRITE_WEBP_QUALITY, 101])  # lossless
    assert ok
    ds = v.create_dataset("image", data=np.frombuffer(webp.tobytes(), dtype=np.int8))
    ds.attrs["format"] = np.string_(image_format)
    d = depth_values() if depth is None else depth
    raw = lz4.block.compress(d.astype(np.float16).tobytes(), store_size=False)
    if depth_bytes is not None:
        raw = depth_bytes(raw)
    ds = v.create_dataset("depth", data=np.frombuffer(raw, dtype=np.int8))
    ds.attrs["format"] = np.string_("lz4half")
    ds.attrs["depth_metric"] = np.string_(metric)
    ds.attrs["extents"] = np.array(extents or [H, W], dtype=np.int32)
    R, t = POSES[k]
    cam = np.array([K["fx"], K["fy"], 0.0, K["cx"], K["cy"], *R.T.reshape(-1), *t], dtype=np.float64)
    if camera is not None:
        cam = camera(cam)
    ds = v.create_dataset("camera", data=cam)
    ds.attrs["format"] = "pinhole".encode("ascii")


def sample(f, name, views=(0, 1), pairs=None, **kw):
    t0 = f.create_group(name + "/frames/t0")
    if pairs is not None:
        t0.attrs["viewpoint_pairs"] = np.array(pairs, dtype=np.int32)
    for k in views:
        write_view(t0, k, **(kw if k == views[0] else {}))


def main():
    with h5py.File(os.path.join(HERE, "demon_small.h5"), "w") as f:
        f.create_group(".config")  # reserved: not a sample
        sample(f, "0000", pairs=[0, 1])
        # Three views, the first listed pair is v2 -> v1; ray-length depth.
        sample(f, "0001", views=(2, 1, 0), pairs=[2, 1, 0, 1], metric="ray_length")
    bad = {
        "bad_format.h5": dict(image_format=b"png"),
        "bad_camera.h5": dict(camera=lambda c: c[:16]),
        "bad_extents.h5": dict(extents=[10, 10]),
        "truncated_depth.h5": dict(depth_bytes=lambda raw: raw[: len(raw) // 2]),
    }
    for name, kw in bad.items():
        with h5py.File(os.path.join(HERE, name), "w") as f:
            sample(f, "0000", **kw)
    with h5py.File(os.path.join(HERE, "missing_view.h5"), "w") as f:
        sample(f, "0000", views=(0,))


if __name__ == "__main__":
    main()
