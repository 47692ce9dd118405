#!/usr/bin/python3
"""Writes the seed corpora of the libFuzzer harnesses (tests/fuzz/corpus/<harness>/): one
small valid file per format a harness reads (the harnesses' first byte, where they have one,
picks the format). Run from the repository root: /usr/bin/python3 scripts/make_fuzz_corpus.py"""
import json
import os
import re
import sqlite3
import struct

import cv2
import numpy as np

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
OUT = os.path.join(ROOT, "tests", "fuzz", "corpus")


def put(harness, name, data):
    d = os.path.join(OUT, harness)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def npy(array, version=1):
    header = "{'descr': '%s', 'fortran_order': False, 'shape': %s, }" % (array.dtype.str, str(array.shape))
    prefix = 10 if version == 1 else 12
    header += " " * ((64 - (prefix + len(header) + 1) % 64) % 64) + "\n"
    size = struct.pack("<H", len(header)) if version == 1 else struct.pack("<I", len(header))
    return b"\x93NUMPY" + bytes([version, 0]) + size + header.encode() + array.tobytes()


def pfm(array, little=True):
    kind = "PF" if array.ndim == 3 else "Pf"
    h, w = array.shape[:2]
    data = np.flipud(array).astype("<f4" if little else ">f4").tobytes()
    return ("%s\n%d %d\n%s\n" % (kind, w, h, "-1.0" if little else "1.0")).encode() + data


def png(image):
    return cv2.imencode(".png", image)[1].tobytes()


def flo(flow):
    h, w = flow.shape[:2]
    return struct.pack("<fii", 202021.25, w, h) + flow.astype("<f4").tobytes()


rng = np.random.default_rng(3)
flow = rng.uniform(-3, 3, (3, 4, 2)).astype(np.float32)
kitti = np.zeros((3, 4, 3), np.uint16)
kitti[..., 0] = 1
kitti[..., 1:] = 32768 + 64
depth = rng.uniform(1, 5, (3, 4)).astype(np.float32)

put("fuzz_flow_file", "flo", b"\x00" + flo(flow))
put("fuzz_flow_file", "pfm", b"\x01" + pfm(np.dstack([flow, np.zeros((3, 4))]).astype(np.float32)))
put("fuzz_flow_file", "npy", b"\x02" + npy(flow))
put("fuzz_flow_file", "png", b"\x03" + png(kitti))
put("fuzz_flow_file", "conf_npy", b"\x02" + npy(depth))

put("fuzz_depth_file", "pfm", b"\x00" + pfm(depth))
put("fuzz_depth_file", "pfm_be", b"\x00" + pfm(depth, little=False))
put("fuzz_depth_file", "npy", b"\x01" + npy(depth))
put("fuzz_depth_file", "npy_u2_be", b"\x01" + npy((depth * 100).astype(">u2")))
put("fuzz_depth_file", "png16", b"\x02" + png((depth * 1000).astype(np.uint16)))
put("fuzz_depth_file", "pgm", b"\x03" + b"P5\n4 3\n255\n" + (depth * 40).astype(np.uint8).tobytes())

put("fuzz_npy_header", "f4", npy(depth))
put("fuzz_npy_header", "i2_be", npy((depth * 10).astype(">i2")))
put("fuzz_npy_header", "u1_3d", npy((rng.uniform(0, 255, (2, 2, 3))).astype(np.uint8)))
put("fuzz_npy_header", "f8_v2", npy(depth.astype(np.float64), version=2))
put("fuzz_npy_header", "bool", npy(depth > 2))

put("fuzz_pfm", "gray", pfm(depth))
put("fuzz_pfm", "color_be", pfm(np.dstack([depth] * 3), little=False))

color = rng.integers(0, 255, (8, 8, 3), dtype=np.uint8)
put("fuzz_image", "png", b"\x01" + png(color))
put("fuzz_image", "png16_gray", b"\x00" + png((depth * 1000).astype(np.uint16)))
put("fuzz_image", "png_palette_like", b"\x01" + png(color[..., 0]))
put("fuzz_image", "jpeg", b"\x01" + cv2.imencode(".jpg", color)[1].tobytes())
put("fuzz_image", "pgm", b"\x00" + b"P5\n4 3\n255\n" + bytes(range(12)))
put("fuzz_image", "ppm16", b"\x01" + b"P6\n2 2\n65535\n" + bytes(range(24)))
put("fuzz_image", "pbm", b"\x00" + b"P4\n9 2\n" + bytes([0xAA, 0x80, 0x55, 0x00]))
# A finding of the fuzzer, kept as a seed: no whitespace after the PNM magic and a DICOM
# signature at offset 128 (cv::imdecode then chose its DICOM reader).
dicom = bytearray(b"P48\n102 " + b"\xff" * 200)
dicom[128:132] = b"DICM"
put("fuzz_image", "pbm_dicom", b"\x01" + bytes(dicom))

scene = {"camera0": {"fx": 500, "fy": 500, "cx": 320, "cy": 240, "width": 640, "height": 480},
         "x0": [[10.5, 20.0], [30.0, 40.0], [50.0, 60.0]], "x1": [[11.0, 20.5], [31.0, 40.0], [52.0, 61.0]],
         "confidence": [0.5, 0.9, 1.0], "is_inlier": [True, True, False],
         "gt_cam1_from_cam0": {"R": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "t": [1, 0, 0]}, "gt_baseline": 0.2}
put("fuzz_scene_json", "scene.json", json.dumps(scene))
put("fuzz_scene_json", "pose.json", json.dumps({"status": "ok", "cam1_from_cam0": scene["gt_cam1_from_cam0"]}))
put("fuzz_scene_json", "pose.txt", "1 0 0 0.5\n0 1 0 0\n0 0 1 0\n0 0 0 1\n")

for name in ("mask_table.yaml", "depth_table.yaml", "synthetic_1000.yaml"):
    with open(os.path.join(ROOT, "docs", "studies", name)) as f:
        put("fuzz_study_config", name, f.read())
put("fuzz_study_config", "small.json", json.dumps({
    "name": "s", "defaults": {"seed": 1},
    "datasets": [{"type": "synthetic", "count": 2}],
    "methods": [{"matcher": ["dis", "sift"], "mask": "grid", "name": "{matcher}"},
                {"depth": "plane-sweep", "refine_pose": "rotation"}]}))

K = "500 0 320 0 500 240 0 0 1"
T = "1 0 0 0.1 0 1 0 0 0 0 1 0 0 0 0 1"
put("fuzz_dataset_lists", "pairs", b"\x00" + ("a.jpg b.jpg 0 0 %s %s %s\n" % (K, K, T)).encode())
put("fuzz_dataset_lists", "list", b"\x01" + ("a.png b.png 500 500 320 240 %s\n" % T).encode())
put("fuzz_dataset_lists", "calib", b"\x02" + b"P0: 718.8 0 607.2 0 0 718.8 185.2 0 0 0 1 0\nP1: 718.8 0 607.2 -386.1 0 718.8 185.2 0 0 0 1 0\n")
put("fuzz_dataset_lists", "tum", b"\x03" + b"# rgb\n1.00 rgb/1.png\n1.10 rgb/2.png\n1.20 rgb/3.png\n|"
    b"1.00 0 0 0 0 0 0 1\n1.05 0.1 0 0 0 0 0 1\n1.10 0.2 0 0 0 0 0 1\n1.15 0.3 0 0 0 0 0 1\n1.20 0.4 0 0 0 0 0 1\n")
cam = "500 0 320\n0 500 240\n0 0 1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n%s 0 0\n640 480\n"
put("fuzz_dataset_lists", "strecha", b"\x04" + (cam % "0" + "|" + cam % "0.5").encode())
put("fuzz_dataset_lists", "entry", b"\x05" + json.dumps({"type": "synthetic", "count": 2, "num_points": 30, "every": 1}).encode())
# A finding of the fuzzer, kept as a seed: a "type" that is not a string.
put("fuzz_dataset_lists", "entry_type_number", b"\x05" + b'{"type": 230, "every": 1}')

put("fuzz_trajectory", "kitti", b"\x00" + b"1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 1 0 1 0 0 0 0 1 0\n1 0 0 2 0 1 0 0 0 0 1 0.1\n")
put("fuzz_trajectory", "kitti13", b"\x00" + b"0 1 0 0 0 0 1 0 0 0 0 1 0\n2 1 0 0 1 0 1 0 0 0 0 1 0\n")
put("fuzz_trajectory", "tum", b"\x01" + b"# t tx ty tz qx qy qz qw\n1.0 0 0 0 0 0 0 1\n2.0 1 0 0 0 0 0.1 0.995\n3.0,2,0,0,0,0,0,1\n")

line = {"study": "s", "dataset": "d", "dataset_index": 0, "pair": "a__b", "method": "dis+sift", "method_index": 0,
        "params": {"mask": "sift", "matcher": "dis"}, "status": "ok", "frame0": 0, "frame1": 1, "gt_baseline": 0.3,
        "cam1_from_cam0": {"R": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "t": [1, 0, 0]},
        "errors": {"rotation_deg": 1.5, "translation_deg": 3.0, "pose_deg": 3.0}, "time_ms": 12.5}
depth_line = dict(line, method="plane-sweep", params={"depth": "plane-sweep"},
                  depth_metrics={"abs_rel": 0.1, "a1": 0.9, "coverage": 1.0, "bad_1": 0.2, "d1_all": None})
put("fuzz_results_jsonl", "results.jsonl", json.dumps(line) + "\n" + json.dumps(dict(line, pair="b__c", frame0=1, frame1=2)) + "\n"
    + json.dumps(dict(line, status="failed", pair="c__d")) + "\n")
put("fuzz_results_jsonl", "depth.jsonl", json.dumps(depth_line) + "\n")

# A COLMAP 3.8 database with two images, keypoints, matches and a verified pair; small pages.
with open(os.path.join(ROOT, "baselines", "colmap", "colmap_database.cc")) as f:
    schema = re.search(r'R"sql\((.*?)\)sql"', f.read(), re.S).group(1)
path = "/tmp/twoview_fuzz_seed.db"
if os.path.exists(path):
    os.remove(path)
db = sqlite3.connect(path)
db.execute("PRAGMA page_size = 512")
db.executescript(schema)
db.execute("INSERT INTO cameras VALUES (1, 1, 640, 480, ?, 1)", (np.array([500, 500, 320.5, 240.5], np.float64).tobytes(),))
for i in (1, 2):
    db.execute("INSERT INTO images (image_id, name, camera_id) VALUES (?, ?, 1)", (i, "im%d.png" % i))
    kp = rng.uniform(0, 400, (3, 6)).astype(np.float32)
    db.execute("INSERT INTO keypoints VALUES (?, 3, 6, ?)", (i, kp.tobytes()))
pair = 1 * 2147483647 + 2
m = np.array([[0, 0], [1, 1], [2, 2]], np.uint32)
db.execute("INSERT INTO matches VALUES (?, 3, 2, ?)", (pair, m.tobytes()))
E = np.eye(3).tobytes()
db.execute("INSERT INTO two_view_geometries VALUES (?, 3, 2, ?, 2, ?, ?, ?, NULL, NULL)", (pair, m.tobytes(), E, E, E))
db.commit()
db.close()
with open(path, "rb") as f:
    put("fuzz_colmap_db", "two_images.db", f.read())
os.remove(path)
