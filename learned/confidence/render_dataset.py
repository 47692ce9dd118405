"""Rendered benchmark pairs with exact ground truth, cached on disk (twoview's `rendered` type).

Pair i of a request is render.render_pair(seed + i, width, height, kind=kinds[i % len(kinds)],
effects, baseline_range, rotation_range_deg), stored as

    CACHE/<key>/manifest.json            renderer version, options, each pair and its files' SHA-256
    CACHE/<key>/seed001000_general/      image0.png image1.png (8-bit gray), depth0.pfm depth1.pfm
                                         (float32 z in metres, camera 0 / camera 1), pair.json
                                         (K, R, t = cam1_from_cam0 in metres, files), and with
                                         --flow flow.flo (exact 0 -> 1) and visible.png (255 = seen)

<key> is a hash of the renderer version (the SHA-256 of render.py, scene.py, textures.py and
this file) and the options that change a pair (size, effects, ranges, flow), so a changed
renderer or option renders into a new folder and never mixes with an old one; seed, count and
kinds only pick pairs within a folder. Pairs already there are reused (checked by size;
--verify also checks their SHA-256), so a killed run resumes where it stopped. The same seed
gives byte-identical files on the same machine and software.

    /usr/bin/python3 learned/confidence/render_dataset.py --cache CACHE --seed 1000 \\
        --count 1000 --kinds general,forward,sideways,planar,rotation --jobs 2

Progress goes to stderr; stdout gets one JSON line ({"dir", "key", "renderer_version",
"pairs", "rendered", "seconds"}, or {"error"} with exit code 2 for bad options or a cache
that disagrees with them).
"""
import argparse
import fcntl
import hashlib
import json
import multiprocessing
import os
import shutil
import sys
import time

# One thread per process: --jobs sets the parallelism, and a BLAS whose thread count varied
# could sum in another order.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

HERE = os.path.dirname(os.path.abspath(__file__))
KINDS = ("general", "forward", "sideways", "planar", "rotation")  # render.KINDS
FORMAT = "twoview-rendered/1"
SOURCES = ("render.py", "scene.py", "textures.py", "render_dataset.py")


class UserError(Exception):
    """Bad options or a cache that disagrees with them: one message, exit code 2."""


def renderer_version():
    """Hash of the files that determine a rendered pair's bytes (as dataset.code_version)."""
    h = hashlib.sha256()
    for name in SOURCES:
        with open(os.path.join(HERE, name), "rb") as f:
            h.update(f.read())
    return h.hexdigest()[:16]


def folder_key(version, options):
    text = json.dumps({"renderer_version": version, "options": options}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:12]


def pair_name(seed, kind):
    return f"seed{seed:06d}_{kind}"


def requested_pairs(seed, count, kinds):
    return [(seed + i, kinds[i % len(kinds)]) for i in range(count)]


# --- writing one pair -----------------------------------------------------------------------

def _pfm(depth):
    """One-channel little-endian PFM, rows bottom to top (learned/io/pfm_format.h)."""
    import numpy as np
    h, w = depth.shape
    return b"Pf\n%d %d\n-1\n" % (w, h) + np.ascontiguousarray(depth[::-1], "<f4").tobytes()


def _flo(flow):
    import numpy as np
    h, w = flow.shape[:2]
    return (np.float32(202021.25).tobytes() + np.array([w, h], "<i4").tobytes() +
            np.ascontiguousarray(flow, "<f4").tobytes())


def _png(image):
    import cv2
    ok, buf = cv2.imencode(".png", image, [cv2.IMWRITE_PNG_COMPRESSION, 3])
    if not ok:
        raise RuntimeError("PNG encoding failed")
    return buf.tobytes()


def encode_pair(p, with_flow):
    """The files of a rendered pair: {name: bytes}."""
    import numpy as np
    images = [np.clip(np.round(p[k]), 0, 255).astype(np.uint8) for k in ("image0", "image1")]
    files = {"image0.png": _png(images[0]), "image1.png": _png(images[1]),
             "depth0.pfm": _pfm(p["depth0"]), "depth1.pfm": _pfm(p["depth1"])}
    if with_flow:
        files["flow.flo"] = _flo(p["flow"])
        files["visible.png"] = _png(p["visible"].astype(np.uint8) * 255)
    return files


def pair_record(p, name, key, files):
    import numpy as np
    R, t = np.asarray(p["R"], float), np.asarray(p["t"], float)
    angle = np.degrees(np.arccos(np.clip((np.trace(R) - 1) / 2, -1, 1)))
    return {"name": name, "seed": int(p["seed"]), "kind": p["kind"], "key": key,
            "K": np.asarray(p["K"], float).tolist(), "R": R.tolist(), "t": t.tolist(),
            "baseline_m": float(np.linalg.norm(t)), "rotation_deg": float(angle),
            "median_depth_m": float(np.median(p["depth0"])),
            "median_flow_px": float(np.median(np.linalg.norm(p["flow"], axis=2))),
            "visible": float(p["visible"].mean()), "moving": float(p["moving"].mean()),
            "files": {f: {"bytes": len(b), "sha256": hashlib.sha256(b).hexdigest()}
                      for f, b in sorted(files.items())}}


def render_one(job):
    """Renders pair (seed, kind) into folder/name atomically (a temporary folder renamed)."""
    folder, key, seed, kind, o = job
    import cv2
    cv2.setNumThreads(1)
    if HERE not in sys.path:
        sys.path.insert(0, HERE)
    from render import render_pair
    t0 = time.time()
    try:
        p = render_pair(seed, o["width"], o["height"], kind=kind, effects=o["effects"],
                        baseline_range=tuple(o["baseline"]),
                        rotation_range_deg=tuple(o["rotation_deg"]),
                        texture=o.get("texture", "smooth"))
    except RuntimeError as e:  # no scene with enough overlap: the ranges are too wide
        raise UserError(f"{e} (kind {kind}, baseline {o['baseline']}, rotation_deg "
                        f"{o['rotation_deg']}: smaller motions leave more overlap)") from None
    files = encode_pair(p, o["flow"])
    name = pair_name(seed, kind)
    tmp = os.path.join(folder, f".tmp-{name}-{os.getpid()}")
    shutil.rmtree(tmp, ignore_errors=True)
    os.makedirs(tmp)
    for f, b in files.items():
        with open(os.path.join(tmp, f), "wb") as fh:
            fh.write(b)
    with open(os.path.join(tmp, "pair.json"), "w") as fh:
        json.dump(pair_record(p, name, key, files), fh, indent=1)
    final = os.path.join(folder, name)
    shutil.rmtree(final, ignore_errors=True)  # an incomplete copy (we hold the lock)
    os.rename(tmp, final)
    return name, time.time() - t0


# --- the cache ------------------------------------------------------------------------------

def load_pair(folder, name, key, verify):
    """The pair's record if its folder is complete (every file of its pair.json there, with
    its size, and with --verify its SHA-256), else None."""
    try:
        with open(os.path.join(folder, name, "pair.json")) as fh:
            rec = json.load(fh)
        if rec.get("key") != key or rec.get("name") != name:
            return None
        for f, info in rec["files"].items():
            path = os.path.join(folder, name, f)
            if os.path.getsize(path) != info["bytes"]:
                return None
            if verify:
                with open(path, "rb") as fh:
                    if hashlib.sha256(fh.read()).hexdigest() != info["sha256"]:
                        return None
        return rec
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return None


def check_manifest(path, version, key, options):
    """An existing manifest must describe this folder's renderer and options."""
    if not os.path.exists(path):
        return {}
    try:
        with open(path) as fh:
            m = json.load(fh)
    except (OSError, ValueError) as e:
        raise UserError(f"{path}: unreadable manifest ({e}); delete the folder to render again")
    for field, want in (("format", FORMAT), ("renderer_version", version), ("key", key),
                        ("options", options)):
        if m.get(field) != want:
            raise UserError(f"{path}: the manifest's {field} {json.dumps(m.get(field))} disagrees "
                            f"with the request's {json.dumps(want)}; this folder was not rendered "
                            "for this request: delete it (or move it away) to render again")
    return m


def write_manifest(folder, version, key, options, request, old):
    pairs = {}
    for name in sorted(os.listdir(folder)):
        if not name.startswith(".") and os.path.isdir(os.path.join(folder, name)):
            rec = load_pair(folder, name, key, verify=False)
            if rec is not None:
                pairs[name] = rec
    requests = list(old.get("requests", []))
    if request not in requests:
        requests.append(request)
    manifest = {"format": FORMAT, "renderer_version": version, "key": key, "options": options,
                "requests": requests, "pairs": pairs}
    path = os.path.join(folder, "manifest.json")
    if manifest != old:
        with open(path + ".tmp", "w") as fh:
            json.dump(manifest, fh, indent=1, sort_keys=True)
        os.replace(path + ".tmp", path)
    return manifest


def other_renderings(cache, key):
    """One line per other folder of the cache (other options or renderer versions)."""
    lines = []
    for name in sorted(os.listdir(cache)):
        path = os.path.join(cache, name, "manifest.json")
        if name != key and os.path.isfile(path):
            try:
                with open(path) as fh:
                    m = json.load(fh)
                lines.append(f"{name} (renderer {m.get('renderer_version')}, "
                             f"{len(m.get('pairs', {}))} pairs, "
                             f"options {json.dumps(m.get('options'))})")
            except (OSError, ValueError):
                lines.append(f"{name} (unreadable manifest)")
    return lines


def _duration(s):
    s = int(round(s))
    return f"{s // 3600}h{s // 60 % 60:02d}m" if s >= 3600 else (
        f"{s // 60}m{s % 60:02d}s" if s >= 60 else f"{s}s")


def ensure(cache, seed, count, kinds, options, jobs, verify=False, log=None):
    """Renders the requested pairs that the cache lacks; returns the summary printed on stdout."""
    log = log or (lambda msg: print(msg, file=sys.stderr, flush=True))
    version = renderer_version()
    key = folder_key(version, options)
    folder = os.path.join(os.path.abspath(cache), key)
    os.makedirs(folder, exist_ok=True)
    lock = open(os.path.join(folder, ".lock"), "w")
    try:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        log(f"render: waiting for another renderer working in {folder}")
        fcntl.flock(lock, fcntl.LOCK_EX)
    with lock:
        old = check_manifest(os.path.join(folder, "manifest.json"), version, key, options)
        for name in os.listdir(folder):  # left by a killed run
            if name.startswith(".tmp-"):
                shutil.rmtree(os.path.join(folder, name), ignore_errors=True)
        wanted = requested_pairs(seed, count, kinds)
        missing = [(s, k) for s, k in wanted
                   if load_pair(folder, pair_name(s, k), key, verify) is None]
        t0 = time.time()
        if missing:
            log(f"render: {folder}: {count - len(missing)} of {count} pairs present, rendering "
                f"{len(missing)} ({options['width']}x{options['height']}, {jobs} jobs)")
            if not old:
                for line in other_renderings(cache, key):
                    log(f"render: (the cache also holds {line})")
            args = [(folder, key, s, k, options) for s, k in missing]
            done, last = 0, t0
            step = max(1, len(missing) // 20)

            def progress(n):
                nonlocal last
                now = time.time()
                if n == len(missing) or n % step == 0 or now - last > 30:
                    last = now
                    el = now - t0
                    eta = el / n * (len(missing) - n)
                    log(f"render: {n}/{len(missing)} pairs ({100 * n // len(missing)}%), "
                        f"elapsed {_duration(el)}, ETA {_duration(eta)}")

            if jobs <= 1:
                for a in args:
                    render_one(a)
                    done += 1
                    progress(done)
            else:
                with multiprocessing.get_context("fork").Pool(min(jobs, len(args))) as pool:
                    for _ in pool.imap_unordered(render_one, args):
                        done += 1
                        progress(done)
            el = time.time() - t0
            log(f"render: {len(missing)} pairs in {_duration(el)} "
                f"({el / len(missing):.2f} s a pair with {jobs} jobs)")
        request = {"seed": seed, "count": count, "kinds": list(kinds)}
        manifest = write_manifest(folder, version, key, options, request, old)
        absent = [pair_name(s, k) for s, k in wanted if pair_name(s, k) not in manifest["pairs"]]
        if absent:
            raise RuntimeError(f"{folder}: pairs {absent[:3]} are still missing after rendering")
    return {"dir": folder, "key": key, "renderer_version": version, "pairs": count,
            "rendered": len(missing), "seconds": round(time.time() - t0, 3)}


def _range(text):
    v = [float(x) for x in text.split(",")]
    if len(v) != 2 or not (0 < v[0] <= v[1]):
        raise argparse.ArgumentTypeError(f"expected LO,HI with 0 < LO <= HI, got '{text}'")
    return v


def _kinds(text):
    v = text.split(",")
    bad = [k for k in v if k not in KINDS]
    if bad or not v or len(set(v)) != len(v):
        raise argparse.ArgumentTypeError(
            f"expected distinct kinds of {','.join(KINDS)}, got '{text}'")
    return v


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cache", required=True, help="folder of the cache (created)")
    ap.add_argument("--seed", type=int, default=0, help="seed of pair 0; pair i uses seed + i")
    ap.add_argument("--count", type=int, default=100)
    ap.add_argument("--kinds", type=_kinds, default=list(KINDS),
                    help="motion kinds, pair i gets kinds[i %% len(kinds)]")
    ap.add_argument("--width", type=int, default=640)
    ap.add_argument("--height", type=int, default=480)
    ap.add_argument("--effects", type=int, choices=(0, 1), default=1,
                    help="photometric effects (exposure, blur, noise, JPEG); 0 = clean radiance")
    ap.add_argument("--baseline", type=_range, default=[0.002, 0.1],
                    help="LO,HI: baseline as a fraction of the scene depth (log-uniform)")
    ap.add_argument("--rotation-deg", type=_range, default=[0.05, 8.0],
                    help="LO,HI: range of the rotation's bound in degrees (log-uniform)")
    ap.add_argument("--flow", action="store_true", help="also write flow.flo and visible.png")
    ap.add_argument("--texture", choices=("smooth", "rich"), default="smooth",
                    help="smooth (the learned confidence's training textures) or rich (detail "
                         "down to the pixel, sharp edges: a pose benchmark)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--verify", action="store_true", help="check every file's SHA-256")
    a = ap.parse_args(argv)
    try:
        if a.count < 1 or a.seed < 0 or a.jobs < 1 or min(a.width, a.height) < 16:
            raise UserError("need count >= 1, seed >= 0, jobs >= 1, width and height >= 16")
        options = {"width": a.width, "height": a.height, "effects": bool(a.effects),
                   "baseline": a.baseline, "rotation_deg": a.rotation_deg, "flow": a.flow}
        if a.texture != "smooth":  # the key of a smooth cache stays what it was
            options["texture"] = a.texture
        summary = ensure(a.cache, a.seed, a.count, a.kinds, options, a.jobs, a.verify)
    except UserError as e:
        print(json.dumps({"error": str(e)}))
        return 2
    print(json.dumps(summary))
    return 0


if __name__ == "__main__":
    sys.exit(main())
