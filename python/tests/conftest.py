"""Shared fixtures: the public RGB-D data (KINTRAJ_DATA_DIR, else ../shared/data next to the
repository, as the C++ tests find it) and seeded synthetic frames."""

import os
import threading
import time
import pathlib

import numpy as np
import pytest

import kintraj

SOURCE_DIR = pathlib.Path(os.environ.get("KINTRAJ_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


def data_dir():
    d = os.environ.get("KINTRAJ_DATA_DIR") or str(SOURCE_DIR.parent / "shared" / "data")
    return pathlib.Path(d)


def data_path(sub):
    """The shared data folder `sub`, or skip the test saying what is missing."""
    p = data_dir() / sub
    if not p.exists():
        pytest.skip(f"SKIPPED: shared data '{sub}' not found in {data_dir()} (set KINTRAJ_DATA_DIR)")
    return p


@pytest.fixture(scope="session")
def teddy_dir():
    return data_path("middlebury-teddy")


@pytest.fixture(scope="session")
def teddy(teddy_dir):
    cam = kintraj.read_camera(teddy_dir / "camera.yaml")
    t = kintraj.read_frame(teddy_dir / "rgb1.png", teddy_dir / "depth1.png", cam)
    t1 = kintraj.read_frame(teddy_dir / "rgb2.png", teddy_dir / "depth2.png", cam)
    return cam, t, t1


@pytest.fixture(scope="session")
def teddy_flow(teddy):
    _, t, t1 = teddy
    return kintraj.scene_flow(t, t1, preset="balanced")


def smooth_texture(rng, height, width, sigma_px=2.0):
    """A seeded random texture in [0.1, 0.9], Gaussian-smoothed (FFT) to sigma_px."""
    noise = rng.standard_normal((height, width))
    fy = np.fft.fftfreq(height)[:, None]
    fx = np.fft.fftfreq(width)[None, :]
    g = np.exp(-2 * (np.pi * sigma_px) ** 2 * (fx ** 2 + fy ** 2))
    t = np.real(np.fft.ifft2(np.fft.fft2(noise) * g))
    t = (t - t.min()) / (t.max() - t.min())
    return (0.1 + 0.8 * t).astype(np.float32)


def translating_plane(frames=20, width=160, height=120, shift_px=2, depth_m=1.0, f_px=200.0, seed=7):
    """Frames of a textured fronto-parallel plane at depth_m that moves shift_px pixels to the
    right per frame (exact integer shifts of one seeded texture), its camera, and the 3-D
    motion per frame in metres: (shift_px * depth_m / f_px, 0, 0)."""
    rng = np.random.default_rng(seed)
    canvas = smooth_texture(rng, height, width + shift_px * frames)
    cam = kintraj.Camera(f_px, f_px, (width - 1) / 2, (height - 1) / 2, 1000.0)
    depth = np.full((height, width), depth_m, np.float32)
    out = []
    for i in range(frames):
        x0 = shift_px * (frames - i)  # the texture moves right: the window moves left
        out.append(kintraj.Frame(np.ascontiguousarray(canvas[:, x0:x0 + width]), depth.copy(), cam, timestamp=i / 30))
    return out, cam, np.array([shift_px * depth_m / f_px, 0.0, 0.0])


def python_stamps_during(fn):
    """Runs fn() while another thread runs Python code; returns (start, end, stamps): when
    fn was called and returned, and the perf_counter times at which the other thread made
    progress."""
    stamps = []
    stop = threading.Event()

    def counter():
        i = 0
        while not stop.is_set():
            i += 1
            if i % 200 == 0:
                stamps.append(time.perf_counter())

    th = threading.Thread(target=counter)
    th.start()
    try:
        time.sleep(0.02)
        start = time.perf_counter()
        fn()
        end = time.perf_counter()
    finally:
        stop.set()
        th.join()
    return start, end, stamps


def python_progress_during(fn, margin_s=0.1):
    """(seconds fn() took, how many progress stamps another thread running Python code made
    strictly inside the call, margin_s after its start and before its end).  A call that
    releases the GIL lets the thread run all along.  (A call that holds it lets the thread
    run only around its ends; but on a loaded machine the return can wait for the GIL for
    longer than the margin, so use python_longest_pause_during to show that a call holds it.)"""
    start, end, stamps = python_stamps_during(fn)
    inside = sum(1 for s in stamps if start + margin_s < s < end - margin_s)
    return end - start, inside


def python_longest_pause_during(fn):
    """(seconds fn() took, the longest time inside the call during which another thread
    running Python code made no progress).  A call that holds the GIL throughout pauses
    the thread for about its whole duration (up to the wait for the GIL on return)."""
    start, end, stamps = python_stamps_during(fn)
    inside = [start] + [s for s in stamps if start < s < end] + [end]
    return end - start, max(b - a for a, b in zip(inside, inside[1:]))


def teddy_sequence(folder, teddy_dir, camera=True):
    """The two Teddy frames as a folder-layout sequence in `folder` (rgb/, depth/ and, when
    `camera`, the Teddy camera.yaml); returns `folder`."""
    import shutil
    for sub in ("rgb", "depth"):
        (folder / sub).mkdir(parents=True)
    for i in (1, 2):
        shutil.copy(teddy_dir / f"rgb{i}.png", folder / "rgb" / f"{i - 1:06d}.png")
        shutil.copy(teddy_dir / f"depth{i}.png", folder / "depth" / f"{i - 1:06d}.png")
    if camera:
        shutil.copy(teddy_dir / "camera.yaml", folder / "camera.yaml")
    return folder

