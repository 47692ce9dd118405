"""The rendered-pairs cache (learned/confidence/render_dataset.py): deterministic bytes with
one or two processes, resume of only what is missing, files that decode to render_pair's
ground truth, and a manifest that must agree with the request."""
import json
import os

import numpy as np
import pytest

import render_dataset as rd
from render import render_pair

W, H = 64, 48
OPTIONS = {"width": W, "height": H, "effects": True, "baseline": [0.002, 0.1],
           "rotation_deg": [0.05, 8.0], "flow": False}


def quiet(_msg):
    pass


def files_of(folder):
    out = {}
    for name in sorted(os.listdir(folder)):
        if name.startswith("seed"):
            for f in sorted(os.listdir(os.path.join(folder, name))):
                with open(os.path.join(folder, name, f), "rb") as fh:
                    out[f"{name}/{f}"] = fh.read()
    return out


def read_pfm(path):
    with open(path, "rb") as fh:
        assert fh.readline() == b"Pf\n"
        w, h = map(int, fh.readline().split())
        assert float(fh.readline()) < 0  # little endian
        return np.frombuffer(fh.read(), "<f4").reshape(h, w)[::-1]


def test_same_seed_gives_the_same_bytes_with_one_or_two_jobs(tmp_path):
    a = rd.ensure(tmp_path / "a", 7, 3, ["general", "planar"], OPTIONS, jobs=1, log=quiet)
    b = rd.ensure(tmp_path / "b", 7, 3, ["general", "planar"], OPTIONS, jobs=2, log=quiet)
    assert a["key"] == b["key"] and a["rendered"] == b["rendered"] == 3
    fa, fb = files_of(a["dir"]), files_of(b["dir"])
    assert sorted(fa) == sorted(fb) and len(fa) == 3 * 5
    assert all(fa[k] == fb[k] for k in fa)
    with open(os.path.join(a["dir"], "manifest.json")) as fh:
        m = json.load(fh)
    assert sorted(m["pairs"]) == ["seed000007_general", "seed000008_planar", "seed000009_general"]
    assert m["requests"] == [{"seed": 7, "count": 3, "kinds": ["general", "planar"]}]


def test_resume_renders_only_the_missing_pair(tmp_path):
    s = rd.ensure(tmp_path, 20, 3, ["forward"], OPTIONS, jobs=1, log=quiet)
    before = files_of(s["dir"])
    os.remove(os.path.join(s["dir"], "seed000021_forward", "depth1.pfm"))
    with open(os.path.join(s["dir"], "seed000022_forward", "image0.png"), "r+b") as fh:
        fh.write(b"xx")  # same size: only --verify notices
    again = rd.ensure(tmp_path, 20, 3, ["forward"], OPTIONS, jobs=1, log=quiet)
    assert again["rendered"] == 1
    verified = rd.ensure(tmp_path, 20, 3, ["forward"], OPTIONS, jobs=1, verify=True, log=quiet)
    assert verified["rendered"] == 1
    assert files_of(s["dir"]) == before
    # A killed run's temporary folder is removed; a request within the folder renders nothing.
    os.makedirs(os.path.join(s["dir"], ".tmp-seed000099_forward-1"))
    assert rd.ensure(tmp_path, 21, 1, ["forward"], OPTIONS, jobs=1, log=quiet)["rendered"] == 0
    assert not [n for n in os.listdir(s["dir"]) if n.startswith(".tmp-")]


def test_files_hold_render_pairs_ground_truth(tmp_path):
    opts = dict(OPTIONS, effects=False, flow=True, baseline=[0.01, 0.05])
    s = rd.ensure(tmp_path, 3, 2, ["sideways", "rotation"], opts, jobs=1, log=quiet)
    for seed, kind in ((3, "sideways"), (4, "rotation")):
        p = render_pair(seed, W, H, kind=kind, effects=False, baseline_range=(0.01, 0.05))
        folder = os.path.join(s["dir"], rd.pair_name(seed, kind))
        with open(os.path.join(folder, "pair.json")) as fh:
            rec = json.load(fh)
        assert rec["kind"] == kind and rec["seed"] == seed
        np.testing.assert_array_equal(np.array(rec["K"]), p["K"])
        np.testing.assert_array_equal(np.array(rec["R"]), p["R"])
        np.testing.assert_array_equal(np.array(rec["t"]), p["t"])
        np.testing.assert_array_equal(read_pfm(os.path.join(folder, "depth0.pfm")), p["depth0"])
        np.testing.assert_array_equal(read_pfm(os.path.join(folder, "depth1.pfm")), p["depth1"])
        with open(os.path.join(folder, "flow.flo"), "rb") as fh:
            flo = fh.read()
        assert np.frombuffer(flo[:4], "<f4")[0] == np.float32(202021.25)
        assert tuple(np.frombuffer(flo[4:12], "<i4")) == (W, H)
        np.testing.assert_array_equal(np.frombuffer(flo[12:], "<f4").reshape(H, W, 2), p["flow"])
        assert rec["files"]["image0.png"]["bytes"] == os.path.getsize(
            os.path.join(folder, "image0.png"))
    # Sideways: the baseline is within the requested fraction of the scene depth; a rotation
    # has none.
    with open(os.path.join(s["dir"], "manifest.json")) as fh:
        pairs = json.load(fh)["pairs"]
    side = pairs["seed000003_sideways"]
    assert 0.01 * 1.5 <= side["baseline_m"] <= 0.05 * 8.0 * 2.2
    assert pairs["seed000004_rotation"]["baseline_m"] == 0.0


def test_the_key_follows_the_options_and_the_renderer_version():
    v = rd.renderer_version()
    assert len(v) == 16
    base = rd.folder_key(v, OPTIONS)
    assert rd.folder_key(v, dict(OPTIONS)) == base
    assert rd.folder_key(v, dict(OPTIONS, effects=False)) != base
    assert rd.folder_key(v, dict(OPTIONS, rotation_deg=[0.05, 4.0])) != base
    assert rd.folder_key("0" * 16, OPTIONS) != base
    assert rd.requested_pairs(10, 4, ["a", "b", "c"]) == [(10, "a"), (11, "b"), (12, "c"),
                                                          (13, "a")]


def test_a_manifest_that_disagrees_is_an_error(tmp_path, capsys):
    s = rd.ensure(tmp_path, 1, 1, ["general"], OPTIONS, jobs=1, log=quiet)
    path = os.path.join(s["dir"], "manifest.json")
    with open(path) as fh:
        m = json.load(fh)
    m["options"]["height"] = 100
    with open(path, "w") as fh:
        json.dump(m, fh)
    with pytest.raises(rd.UserError, match="the manifest's options .* disagrees with the request"):
        rd.ensure(tmp_path, 1, 1, ["general"], OPTIONS, jobs=1, log=quiet)
    argv = ["--cache", str(tmp_path), "--seed", "1", "--count", "1", "--kinds", "general",
            "--width", str(W), "--height", str(H), "--jobs", "1"]
    assert rd.main(argv) == 2
    assert "disagrees" in json.loads(capsys.readouterr().out.strip().splitlines()[-1])["error"]


def test_a_pair_without_a_valid_scene_is_a_user_error(tmp_path, monkeypatch):
    import render

    def no_scene(seed, *args, **kwargs):
        raise RuntimeError(f"render_pair(seed={seed}): no valid scene in 20 attempts")

    monkeypatch.setattr(render, "render_pair", no_scene)
    with pytest.raises(rd.UserError, match="seed=5.*kind forward.*smaller motions"):
        rd.ensure(tmp_path, 5, 1, ["forward"], OPTIONS, jobs=1, log=quiet)
