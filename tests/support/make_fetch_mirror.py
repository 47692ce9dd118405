#!/usr/bin/python3
"""Builds a small file:// mirror of the official URLs of scripts/fetch_data.py for its test:
MIRROR/HOST/PATH holds a tiny stand-in of each file (same archive layout as the real ones).
Prints the SHA-256 of the TUM archive."""
import hashlib
import io
import os
import sys
import tarfile
import zipfile

mirror = sys.argv[1]


def put(url_path, data):
    path = os.path.join(mirror, url_path)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data)
    return path


def tar_of(files):
    buf = io.BytesIO()
    with tarfile.open(fileobj=buf, mode="w:gz") as t:
        for name, data in files.items():
            info = tarfile.TarInfo(name)
            info.size = len(data)
            t.addfile(info, io.BytesIO(data))
    return buf.getvalue()


def zip_of(files):
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w") as z:
        for name, data in files.items():
            z.writestr(name, data)
    return buf.getvalue()


# TUM: 30 Hz frames for 12 s from 1341847980.0, 100 Hz ground truth (camera moving along x).
top = "rgbd_dataset_freiburg3_long_office_household/"
files, rgb, depth, gt = {}, ["# color images"], ["# depth maps"], ["# ground truth"]
for k in range(360):
    t = 1341847980.0 + k / 30.0
    rgb.append("%.6f rgb/%.6f.png" % (t, t))
    depth.append("%.6f depth/%.6f.png" % (t + 0.00003, t + 0.00003))
    files[top + "rgb/%.6f.png" % t] = b"png"
    files[top + "depth/%.6f.png" % (t + 0.00003)] = b"png"
for k in range(1200):
    t = 1341847980.0 + k / 100.0
    gt.append("%.4f %.4f 0 0 0 0 0 1" % (t, 0.1 * k / 100.0))
files[top + "rgb.txt"] = ("\n".join(rgb) + "\n").encode()
files[top + "depth.txt"] = ("\n".join(depth) + "\n").encode()
files[top + "groundtruth.txt"] = ("\n".join(gt) + "\n").encode()
tum = tar_of(files)
put("cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_long_office_household.tgz", tum)

# Middlebury flow: frames and GT in two zips, one top folder each.
put("vision.middlebury.edu/flow/data/comp/zip/other-color-twoframes.zip",
    zip_of({"other-data/Venus/frame10.png": b"a", "other-data/Venus/frame11.png": b"b"}))
put("vision.middlebury.edu/flow/data/comp/zip/other-gt-flow.zip", zip_of({"other-gt-flow/Venus/flow10.flo": b"c"}))
# A plain file.
put("raw.githubusercontent.com/magicleap/SuperGluePretrainedNetwork/master/assets/scannet_test_pairs_with_gt.txt",
    b"a.jpg b.jpg 0 0\n")
# SuperGlue's ScanNet sample: a list and the images it names.
put("raw.githubusercontent.com/magicleap/SuperGluePretrainedNetwork/master/assets/scannet_sample_pairs_with_gt.txt",
    b"s0_a.jpg s0_b.jpg 0 0\n")
for name in ("s0_a.jpg", "s0_b.jpg"):
    put("raw.githubusercontent.com/magicleap/SuperGluePretrainedNetwork/master/assets/scannet_sample_images/" + name, b"j")
print(hashlib.sha256(tum).hexdigest())
