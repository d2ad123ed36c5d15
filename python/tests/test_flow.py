"""Scene flow: the Teddy pair against its ground truth and the C++ test's bar, the (H, W, 3)
layout, argument errors, and the GIL released while solving."""

import os
import random
import subprocess
import sys
import textwrap
import threading

import numpy as np
import pytest

import kintraj
from conftest import python_longest_pause_during, python_progress_during


def read_pfm(path):
    """A 3-channel PFM as (H, W, 3) float32, top row first (PFM stores rows bottom to top)."""
    with open(path, "rb") as f:
        assert f.readline().strip() == b"PF"
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        data = np.frombuffer(f.read(), dtype="<f4" if scale < 0 else ">f4")
    return data.reshape(h, w, 3)[::-1].astype(np.float32)


def test_teddy_mean_motion_is_the_camera_baseline(teddy_flow):
    # The camera translates by B = 0.10 m along +X: every point moves by (-0.1, 0, 0) m.
    v = teddy_flow
    assert v.shape == (375, 450, 3) and v.dtype == np.float32 and v.flags["C_CONTIGUOUS"]
    mean = np.nanmean(v.reshape(-1, 3), axis=0)
    assert mean[0] == pytest.approx(-0.10, abs=0.005)
    assert abs(mean[1]) < 0.003 and abs(mean[2]) < 0.003


def test_teddy_meets_the_cpp_tests_bar_against_ground_truth(teddy_dir, teddy, teddy_flow):
    # The C++ test "Teddy: the balanced preset meets RMS_OF <= 1 px, EPE3D <= 5 mm, density
    # >= 99 percent" (docs/scene_flow.md: EPE3D 2.09 mm): the same numbers through the module.
    gt = read_pfm(teddy_dir / "gt_scene_flow.pfm")
    mask = kintraj.read_image(teddy_dir / "gt_mask.png") > 0
    assert gt.shape == teddy_flow.shape and mask.shape == gt.shape[:2]
    scored = mask & np.isfinite(teddy[1].depth)
    est = teddy_flow[scored]
    has = np.all(np.isfinite(est), axis=1)
    epe_mm = 1000 * np.linalg.norm(est[has] - gt[scored][has], axis=1).mean()
    print(f"Teddy balanced through Python: EPE3D {epe_mm:.2f} mm, density {has.mean():.4f}")
    assert epe_mm <= 5.0
    assert abs(epe_mm - 2.09) < 0.3  # the C++ solver's number in docs/scene_flow.md
    assert has.mean() >= 0.99
    # Pixel by pixel, the sign of vx is the ground truth's nearly everywhere.
    assert np.mean(np.sign(est[has, 0]) == np.sign(gt[scored][has, 0])) > 0.99


def test_occlusion_fill_mends_teddys_occluded_pixels(teddy_dir, teddy, teddy_flow):
    # docs/scene_flow.md, "Occlusions": Middlebury's all.png minus nonocc.png are the pixels of
    # frame t hidden in frame t+1; there the fill must bring the error down (C++: RMS_OF over
    # all.png 1.20 -> 0.97 px), and it changes only a minority of the pixels.
    _, t, t1 = teddy
    filled = kintraj.scene_flow(t, t1, preset="balanced", occlusion_fill=True)
    assert filled.shape == teddy_flow.shape and filled.dtype == np.float32
    gt = read_pfm(teddy_dir / "gt_scene_flow.pfm")
    def mask(name):
        m = kintraj.read_image(teddy_dir / "original" / name)
        return (m[..., 0] if m.ndim == 3 else m) == 255
    occluded = mask("all.png") & ~mask("nonocc.png") & np.isfinite(t.depth)
    def epe_mm(v, where):
        e = np.linalg.norm(v[where] - gt[where], axis=1)
        return 1000 * np.nanmean(e)
    before, after = epe_mm(teddy_flow, occluded), epe_mm(filled, occluded)
    print(f"Teddy occluded pixels: EPE3D {before:.2f} -> {after:.2f} mm")
    assert after < 0.85 * before
    changed = np.any(filled != teddy_flow, axis=2) & np.all(np.isfinite(teddy_flow), axis=2)
    assert 0.02 < changed.mean() < 0.25
    with pytest.raises(TypeError):
        kintraj.scene_flow(t, t1, "balanced", True)  # keyword only


def test_flow_arguments_are_checked(teddy):
    cam, t, t1 = teddy
    with pytest.raises(ValueError, match="unknown preset 'quick'"):
        kintraj.scene_flow(t, t1, preset="quick")
    small = kintraj.Frame(np.full((40, 50), 0.5, np.float32), np.ones((40, 50), np.float32), cam)
    with pytest.raises(ValueError, match="frame t is 450x375 but frame t\\+1 is 50x40"):
        kintraj.scene_flow(t, small)
    with pytest.raises(TypeError):
        kintraj.scene_flow(t, np.zeros((375, 450), np.float32))


def test_scene_flow_releases_the_gil(teddy):
    _, t, t1 = teddy
    elapsed, inside = python_progress_during(lambda: kintraj.scene_flow(t, t1, preset="accurate"))
    print(f"another thread made {inside} progress stamps during a {elapsed * 1000:.0f} ms solve")
    assert elapsed > 0.3
    assert inside > 20


def test_the_gil_measure_sees_a_call_that_holds_the_gil():
    # Control for the test above: sorting Python floats is C code that keeps the GIL throughout.
    rng = random.Random(0)
    data = [rng.random() for _ in range(2_000_000)]
    elapsed, pause = python_longest_pause_during(lambda: sorted(data))
    print(f"sorting paused the other thread for {pause * 1000:.0f} of {elapsed * 1000:.0f} ms")
    assert elapsed > 0.3
    assert pause > 0.5 * elapsed


def test_two_threads_solve_at_once_and_agree(teddy):
    _, t, t1 = teddy
    out = [None, None]

    def run(k):
        out[k] = kintraj.scene_flow(t, t1, preset="fast")

    threads = [threading.Thread(target=run, args=(k,)) for k in range(2)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    np.testing.assert_array_equal(out[0], out[1])


def test_run_opencv_on_openmp_leaves_the_realtime_flow_unchanged(teddy_dir):
    """In a process of its own (the switch is process-wide): the realtime preset (its DIS start is
    OpenCV's parallel loop) gives the same flow, bit for bit, before and after the switch."""
    script = textwrap.dedent(f"""
        import numpy as np, kintraj
        d = {str(teddy_dir)!r}
        cam = kintraj.read_camera(d + "/camera.yaml")
        t = kintraj.read_frame(d + "/rgb1.png", d + "/depth1.png", cam)
        t1 = kintraj.read_frame(d + "/rgb2.png", d + "/depth2.png", cam)
        before = kintraj.scene_flow(t, t1, preset="realtime")
        assert kintraj.run_opencv_on_openmp() is True
        after = kintraj.scene_flow(t, t1, preset="realtime")
        assert np.isfinite(before).any()
        np.testing.assert_array_equal(before, after)
        print("same")
    """)
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300, env=os.environ.copy())
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "same"
