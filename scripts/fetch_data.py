#!/usr/bin/python3
"""Download a public data set the docs use, check it, unpack it and lay it out as the study
configs (docs/studies/*.yaml) read it under one data root:

    scripts/fetch_data.py tum-fr3-office --to DATA
    twoview study --config docs/studies/acceptance.yaml --data-root DATA

Standard library only. Every file comes from its official URL and is checked against the
SHA-256 recorded below. A file whose sum is not recorded yet ("unverified") is refused unless
--allow-unverified is given; then its sum is printed and written to DATA/SHA256SUMS so that it
can be recorded. --mirror BASE fetches https://HOST/PATH from BASE/HOST/PATH instead (a local
file:// copy, or a proxy). Licences differ per set: see each set's `licence`.

Without a network, fetch the files elsewhere (the URLs: `--list --urls`), put them where
`--list --urls` says, and check the layout:

    scripts/fetch_data.py --verify DATA [DATASET]
"""
import argparse
import hashlib
import os
import shutil
import sys
import tarfile
import tempfile
import urllib.parse
import urllib.request
import zipfile

from data_layout import CHECKS, read_list  # the files a complete copy of each set holds

TUM = "https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_long_office_household.tgz"
MB_STEREO = "https://vision.middlebury.edu/stereo/data"
MB_FLOW = "https://vision.middlebury.edu/flow/data/comp/zip"
STRECHA = "https://documents.epfl.ch/groups/c/cv/cvlab-unit/www/data/multiview"
SUPERGLUE = "https://raw.githubusercontent.com/magicleap/SuperGluePretrainedNetwork/master/assets"

# name -> {"files": [(url, sha256 or None, unpack: "tgz" | "zip" | None, target)], "layout": fn}
# target: where the file (or the archive's contents) goes, relative to the data root.
DATASETS = {
    "tum-fr3-office": {
        "help": "TUM RGB-D fr3/long_office_household (RGB, depth, ground truth)",
        "licence": "CC BY 4.0 (cite Sturm et al., IROS 2012)",
        "files": [(TUM, None, "tgz", "tum_fr3_long_office_household")],
        "layout": "tum",
    },
    "middlebury-stereo": {
        "help": "Middlebury stereo tsukuba, venus (2001) and teddy (2003) with GT disparity",
        "licence": "free use with citation (Scharstein & Szeliski, IJCV 2002, CVPR 2003)",
        "files": [
            (MB_STEREO + "/scenes2001/data/tsukuba/scene1.row3.col3.ppm", None, None, "middlebury_stereo/tsukuba/im3.ppm"),
            (MB_STEREO + "/scenes2001/data/tsukuba/scene1.row3.col4.ppm", None, None, "middlebury_stereo/tsukuba/im4.ppm"),
            (MB_STEREO + "/scenes2001/data/tsukuba/truedisp.row3.col3.pgm", None, None, "middlebury_stereo/tsukuba/disp3.pgm"),
            (MB_STEREO + "/scenes2001/data/venus/im2.ppm", None, None, "middlebury_stereo/venus/im2.ppm"),
            (MB_STEREO + "/scenes2001/data/venus/im6.ppm", None, None, "middlebury_stereo/venus/im6.ppm"),
            (MB_STEREO + "/scenes2001/data/venus/disp2.pgm", None, None, "middlebury_stereo/venus/disp2.pgm"),
            (MB_STEREO + "/scenes2003/newdata/teddy/im2.png", None, None, "middlebury_stereo/teddy/im2.png"),
            (MB_STEREO + "/scenes2003/newdata/teddy/im6.png", None, None, "middlebury_stereo/teddy/im6.png"),
            (MB_STEREO + "/scenes2003/newdata/teddy/disp2.png", None, None, "middlebury_stereo/teddy/disp2.png"),
        ],
    },
    "middlebury-flow": {
        "help": "Middlebury optical flow 'other' set: colour frame pairs and GT flow",
        "licence": "free use with citation (Baker et al., IJCV 2011)",
        "files": [
            (MB_FLOW + "/other-color-twoframes.zip", None, "zip", "middlebury_flow"),
            (MB_FLOW + "/other-gt-flow.zip", None, "zip", "middlebury_flow"),
        ],
    },
    "strecha-fountain": {
        "help": "Strecha et al. fountain-P11: 11 images with ground-truth cameras",
        "licence": "EPFL CVLab, research use (cite Strecha et al., CVPR 2008)",
        "files": [
            (STRECHA + "/fountain_dense_images.tar.gz", None, "tgz", "strecha_fountain-P11/images"),
            (STRECHA + "/fountain_dense_cameras.tar.gz", None, "tgz", "strecha_fountain-P11/gt_dense_cameras"),
        ],
    },
    "kitti-odometry-poses": {
        "help": "KITTI odometry ground-truth poses of sequences 00-10 (images need a KITTI account)",
        "licence": "CC BY-NC-SA 3.0 (non-commercial)",
        "files": [("https://s3.eu-central-1.amazonaws.com/avg-kitti/data_odometry_poses.zip", None, "zip", "kitti_odometry")],
    },
    "scannet-sample": {
        "help": "SuperGlue's 15 ScanNet sample pairs with their images (pairs_with_gt.txt + images/)",
        "licence": "SuperGlue licence (non-commercial research) + ScanNet Terms of Use",
        "files": [(SUPERGLUE + "/scannet_sample_pairs_with_gt.txt", None, None, "scannet_superglue/pairs_with_gt.txt")],
        "layout": "scannet_sample",
    },
    "scannet-pairs": {
        "help": "SuperGlue's 1500 ScanNet test pairs with K and T_0to1 (images: ScanNet's terms, not fetched)",
        "licence": "SuperGlue licence (non-commercial) + ScanNet Terms of Use",
        "files": [(SUPERGLUE + "/scannet_test_pairs_with_gt.txt", None, None, "scannet_superglue/scannet_test_pairs_with_gt.txt")],
    },
}


def fail(message):
    sys.exit("fetch_data.py: " + message)


def recorded_sums(root):
    """url -> SHA-256 from DATA/SHA256SUMS (written by earlier fetches) and the table above."""
    sums = {url: sha for spec in DATASETS.values() for url, sha, _, _ in spec["files"] if sha}
    path = os.path.join(root, "SHA256SUMS")
    if os.path.isfile(path):
        with open(path) as f:
            for line in f:
                parts = line.split()
                if len(parts) >= 2 and len(parts[0]) == 64:
                    sums.setdefault(parts[1], parts[0])
    return sums


def verify(root, names):
    """Prints, per data set, whether its layout is complete under root (and whether the files
    fetched as they are match a recorded SHA-256). Returns the exit code: 0 when every set
    asked for is complete (with no name: every set that is there at all), 1 otherwise."""
    if not os.path.isdir(root):
        fail("--verify %s: no such folder" % root)
    sums = recorded_sums(root)
    bad = 0
    for name in names or sorted(DATASETS):
        need = CHECKS[name](root)
        missing = [p for p in need if not os.path.isfile(p)]
        if missing and len(missing) == len(need) and not names:
            print("%-22s absent" % name)
            continue
        wrong = []
        for url, _, kind, target in DATASETS[name]["files"]:
            path = os.path.join(root, target)
            if kind is None and url in sums and os.path.isfile(path) and sha256_of(path) != sums[url]:
                wrong.append(path)
        if not missing and not wrong:
            print("%-22s complete (%d files)" % (name, len(need)))
            continue
        bad += 1
        print("%-22s INCOMPLETE: %d of %d files missing%s" % (
            name, len(missing), len(need), ", %d with a wrong SHA-256" % len(wrong) if wrong else ""))
        for p in missing[:20]:
            print("    missing: %s" % os.path.relpath(p, root))
        if len(missing) > 20:
            print("    ... and %d more" % (len(missing) - 20))
        for p in wrong:
            print("    SHA-256 differs from the recorded one: %s" % os.path.relpath(p, root))
        if name == "tum-fr3-office" and any("seq_1hz" in p or "clip_30hz" in p for p in missing):
            print("    (the sub-sequences are made from the unpacked sequence by: "
                  "scripts/fetch_data.py tum-fr3-office --to %s --layout-only)" % root)
    return 1 if bad else 0


def manual_steps(name, root):
    """Where each file of a data set goes when it is fetched by hand."""
    lines = []
    for url, _, kind, target in DATASETS[name]["files"]:
        how = {"tgz": "unpack the .tgz into", "zip": "unpack the .zip into"}.get(kind, "save as")
        lines.append("  %s\n    -> %s %s" % (url, how, os.path.join(root, target)))
    return "\n".join(lines)


def source_url(url, mirror):
    if not mirror:
        return url
    parts = urllib.parse.urlsplit(url)
    return mirror.rstrip("/") + "/" + parts.netloc + parts.path


def download(url, path):
    with urllib.request.urlopen(url) as response, open(path, "wb") as out:
        shutil.copyfileobj(response, out, 1 << 20)


def sha256_of(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def safe_members(names, dest):
    """Refuses archive members that would land outside dest (absolute paths, '..')."""
    root = os.path.realpath(dest)
    for name in names:
        target = os.path.realpath(os.path.join(dest, name))
        if target != root and not target.startswith(root + os.sep):
            fail("archive member %r points outside %s" % (name, dest))


def unpack(archive, kind, dest):
    """Unpacks into dest; a single top-level folder (as in TUM's archives) is stripped."""
    tmp = tempfile.mkdtemp(dir=os.path.dirname(dest) or ".")
    try:
        if kind == "tgz":
            with tarfile.open(archive) as t:
                safe_members(t.getnames(), tmp)
                t.extractall(tmp)
        else:
            with zipfile.ZipFile(archive) as z:
                safe_members(z.namelist(), tmp)
                z.extractall(tmp)
        entries = os.listdir(tmp)
        top = os.path.join(tmp, entries[0]) if len(entries) == 1 and os.path.isdir(os.path.join(tmp, entries[0])) else tmp
        os.makedirs(dest, exist_ok=True)
        for name in os.listdir(top):
            target = os.path.join(dest, name)
            if os.path.isdir(target) and os.path.isdir(os.path.join(top, name)):
                shutil.copytree(os.path.join(top, name), target, dirs_exist_ok=True)
            else:
                shutil.move(os.path.join(top, name), target)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def write_list(path, rows, header):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(header + "\n")
        for t, name in rows:
            f.write("%.6f ../%s\n" % (t, name))


def layout_tum(root):
    """The sub-sequences the study configs read: seq_1hz (11 frames about 1 s apart) and
    clip_30hz_rgbd (16 consecutive RGB-D frames), both from the sequence's first frame at or
    after 1341847980.72 and both finding ../groundtruth.txt."""
    seq = os.path.join(root, "tum_fr3_long_office_household")
    rgb, depth = read_list(os.path.join(seq, "rgb.txt")), read_list(os.path.join(seq, "depth.txt"))
    start = next(i for i, (t, _) in enumerate(rgb) if t >= 1341847980.72)
    picked, next_t = [], rgb[start][0]
    for t, name in rgb[start:]:
        if t >= next_t - 0.02 and len(picked) < 11:
            picked.append((t, name))
            next_t = t + 1.0
    write_list(os.path.join(seq, "seq_1hz", "rgb.txt"), picked, "# time image (1 Hz subset)")
    clip = rgb[start:start + 16]
    write_list(os.path.join(seq, "clip_30hz_rgbd", "rgb.txt"), clip, "# time image")
    near = [min(depth, key=lambda d: abs(d[0] - t)) for t, _ in clip]
    write_list(os.path.join(seq, "clip_30hz_rgbd", "depth.txt"), near, "# time depth")


def layout_scannet_sample(root, get):
    """The images the sample list names, from the same repository, into images/."""
    folder = os.path.join(root, "scannet_superglue")
    names = set()
    with open(os.path.join(folder, "pairs_with_gt.txt")) as f:
        for line in f:
            if line.strip():
                names.update(line.split()[:2])
    for name in sorted(names):
        get(SUPERGLUE + "/scannet_sample_images/" + name, os.path.join(folder, "images", name))


LAYOUTS = {"tum": lambda root, get: layout_tum(root), "scannet_sample": layout_scannet_sample}


class Fetcher:
    """Downloads one file at a time from its URL (or the mirror), checks its SHA-256 and
    remembers the sums for SHA256SUMS."""

    def __init__(self, name, mirror, allow_unverified, expected, tmp, root):
        self.name, self.mirror, self.allow, self.expected, self.tmp = name, mirror, allow_unverified, expected, tmp
        self.root = root
        self.sums = []

    def __call__(self, url, dest, sha=None, kind=None):
        sha = self.expected.get(url, sha)
        if sha is None and not self.allow:
            fail("%s: no SHA-256 recorded for %s (unverified); rerun with --allow-unverified to "
                 "download it anyway and record the printed sum" % (self.name, url))
        path = os.path.join(self.tmp, "%d_%s" % (len(self.sums), os.path.basename(urllib.parse.urlsplit(url).path)))
        src = source_url(url, self.mirror)
        print("fetching %s" % src, file=sys.stderr)
        try:
            download(src, path)
        except Exception as e:  # urllib raises several types; all mean the same here
            fail("%s: cannot download %s (%s).\nWithout a network, fetch the files on another "
                 "machine and place them by hand:\n%s\nthen lay them out and check them with: "
                 "scripts/fetch_data.py %s --to %s --layout-only" % (
                     self.name, src, e, manual_steps(self.name, self.root), self.name, self.root))
        got = sha256_of(path)
        if sha is not None and got != sha:
            fail("%s: SHA-256 mismatch for %s: expected %s, got %s" % (self.name, url, sha, got))
        if sha is None:
            print("WARNING: %s is unverified (no recorded SHA-256); its sum is %s" % (url, got), file=sys.stderr)
        self.sums.append("%s  %s%s" % (got, url, "" if sha else "  (unverified)"))
        if kind:
            unpack(path, kind, dest)
        else:
            os.makedirs(os.path.dirname(dest), exist_ok=True)
            shutil.move(path, dest)


def fetch(name, root, mirror, allow_unverified, expected):
    spec = DATASETS[name]
    os.makedirs(root, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=root) as tmp:
        get = Fetcher(name, mirror, allow_unverified, expected, tmp, root)
        for url, sha, kind, target in spec["files"]:
            get(url, os.path.join(root, target), sha, kind)
        if spec.get("layout"):
            LAYOUTS[spec["layout"]](root, get)
    with open(os.path.join(root, "SHA256SUMS"), "a") as f:
        f.write("".join(s + "\n" for s in get.sums))
    print("%s: done under %s (licence: %s)" % (name, root, spec["licence"]), file=sys.stderr)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("dataset", nargs="?", help="one of: " + ", ".join(sorted(DATASETS)))
    p.add_argument("--to", help="data root (the folder given to twoview study --data-root)")
    p.add_argument("--mirror", help="fetch https://HOST/PATH from MIRROR/HOST/PATH (e.g. file:///srv/mirror)")
    p.add_argument("--allow-unverified", action="store_true", help="download files whose SHA-256 is not recorded")
    p.add_argument("--sha256", action="append", default=[], metavar="URL=SUM",
                   help="expected SHA-256 of a file (overrides the recorded one; repeatable)")
    p.add_argument("--list", action="store_true", help="list the data sets and exit")
    p.add_argument("--urls", action="store_true",
                   help="with --list: each file's URL and where it goes under --to (default DATA)")
    p.add_argument("--layout-only", action="store_true",
                   help="only lay out files already under --to (after fetching them by hand)")
    p.add_argument("--verify", metavar="DIR",
                   help="check the layout of a local copy (the data set given, or every one there) "
                        "and the SHA-256 of files whose sum is recorded; exit 1 when incomplete")
    a = p.parse_args()
    if a.verify:
        if a.dataset and a.dataset not in DATASETS:
            fail("unknown data set %r (known: %s)" % (a.dataset, ", ".join(sorted(DATASETS))))
        sys.exit(verify(a.verify, [a.dataset] if a.dataset else []))
    if a.list or not a.dataset:
        for name in sorted(DATASETS):
            d = DATASETS[name]
            verified = all(f[1] for f in d["files"])
            print("%-22s %s [%s; %s]" % (name, d["help"], d["licence"], "verified" if verified else "unverified sums"))
            if a.urls:
                print(manual_steps(name, a.to or "DATA"))
        return
    if a.dataset not in DATASETS:
        fail("unknown data set %r (known: %s)" % (a.dataset, ", ".join(sorted(DATASETS))))
    if not a.to:
        fail("--to DIR is required")
    expected = {}
    for item in a.sha256:
        url, _, digest = item.rpartition("=")
        if not url or len(digest) != 64:
            fail("--sha256 %r: expected URL=SHA256 (64 hex digits)" % item)
        expected[url] = digest.lower()
    if a.layout_only:
        layout = DATASETS[a.dataset].get("layout")
        if layout == "tum":
            layout_tum(a.to)
        elif layout:
            fail("%s: its layout step downloads files; run it without --layout-only" % a.dataset)
        sys.exit(verify(a.to, [a.dataset]))
    fetch(a.dataset, a.to, a.mirror, a.allow_unverified, expected)


if __name__ == "__main__":
    main()
