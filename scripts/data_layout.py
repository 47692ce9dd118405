"""What a complete local copy of each data set holds (scripts/fetch_data.py --verify and
--layout-only): per set, the list of files that must exist under the data root; a missing file
is named, one entry each. TUM lists (rgb.txt, depth.txt) are read here too, since their entries
are part of the layout."""
import glob
import os


def read_list(path):
    """(timestamp, name) lines of a TUM list, comments skipped."""
    rows = []
    with open(path) as f:
        for line in f:
            if line.strip() and not line.startswith("#"):
                t, name = line.split()[:2]
                rows.append((float(t), name))
    return rows


def listed_files(list_path):
    """The files a TUM list (rgb.txt, depth.txt) names, relative to its folder."""
    folder = os.path.dirname(list_path)
    return [os.path.normpath(os.path.join(folder, name)) for _, name in read_list(list_path)]


def check_tum(root):
    seq = os.path.join(root, "tum_fr3_long_office_household")
    need = [os.path.join(seq, "groundtruth.txt")]
    lists = [os.path.join(seq, "seq_1hz", "rgb.txt"), os.path.join(seq, "clip_30hz_rgbd", "rgb.txt"),
             os.path.join(seq, "clip_30hz_rgbd", "depth.txt")]
    need += lists
    for lst in lists:
        if os.path.isfile(lst):
            need += listed_files(lst)
    return need


def check_counted(folder, patterns, count):
    """`count` files matching one of `patterns` in `folder`, as one entry per missing file."""
    found = sorted(set(f for p in patterns for f in glob.glob(os.path.join(folder, p))))
    if len(found) >= count:
        return found[:count]
    return found + [os.path.join(folder, "%s (%d of %d found)" % ("|".join(patterns), len(found), count))]


def check_one_of(root, *names):
    """The first of several accepted names (e.g. the .ppm a download gives or a .png copy)."""
    paths = [os.path.join(root, n) for n in names]
    return next((p for p in paths if os.path.isfile(p)), " or ".join(paths))


def check_middlebury_stereo(root):
    mb = os.path.join(root, "middlebury_stereo")
    need = []
    for scene, files in (("tsukuba", ("im3", "im4", "disp3")), ("venus", ("im2", "im6", "disp2")),
                         ("teddy", ("im2", "im6", "disp2"))):
        for f in files:
            need.append(check_one_of(os.path.join(mb, scene), f + ".ppm", f + ".png", f + ".pgm"))
    return need


def check_middlebury_flow(root):
    need = []
    for seq in ("Dimetrodon", "Hydrangea", "RubberWhale", "Venus"):
        folder = os.path.join(root, "middlebury_flow", seq)
        need += [os.path.join(folder, "frame10.png"), os.path.join(folder, "frame11.png"),
                 os.path.join(folder, "flow10.flo")]
    return need


def check_strecha(root):
    base = os.path.join(root, "strecha_fountain-P11")
    return (check_counted(os.path.join(base, "images"), ["*.jpg", "*.png"], 11) +
            check_counted(os.path.join(base, "gt_dense_cameras"), ["*.camera"], 11))


def check_kitti_poses(root):
    return [os.path.join(root, "kitti_odometry", "poses", "%02d.txt" % i) for i in range(11)]


def check_scannet_sample(root):
    folder = os.path.join(root, "scannet_superglue")
    pairs = os.path.join(folder, "pairs_with_gt.txt")
    need = [pairs]
    if os.path.isfile(pairs):
        with open(pairs) as f:
            for line in f:
                if line.strip():
                    need += [os.path.join(folder, "images", n) for n in line.split()[:2]]
    return need


CHECKS = {
    "tum-fr3-office": check_tum,
    "middlebury-stereo": check_middlebury_stereo,
    "middlebury-flow": check_middlebury_flow,
    "strecha-fountain": check_strecha,
    "kitti-odometry-poses": check_kitti_poses,
    "scannet-sample": check_scannet_sample,
    "scannet-pairs": lambda root: [os.path.join(root, "scannet_superglue", "scannet_test_pairs_with_gt.txt")],
}
