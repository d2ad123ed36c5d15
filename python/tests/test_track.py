"""Tracking: a synthetic translating plane moves by the known amount; a two-frame Teddy
sequence moves by the baseline; trajectories from numpy; descriptors."""

import shutil

import numpy as np
import pytest

import kintraj
from conftest import smooth_texture, teddy_sequence, translating_plane


def test_tracks_of_a_translating_plane_move_by_the_known_amount():
    frames, cam, step_m = translating_plane(frames=20, shift_px=2)
    tracks = kintraj.track(frames, flow_preset="fast", length=15)
    assert len(tracks) > 50
    for tr in tracks:
        assert tr.points.shape == (16, 3) and tr.pixels.shape == (16, 2)
        assert tr.points.dtype == np.float64 and tr.pixels.dtype == np.float32
        assert 0 <= tr.start_frame and tr.end_frame == tr.start_frame + 16 <= 20
    steps = np.concatenate([np.diff(tr.points, axis=0) for tr in tracks])
    pixel_steps = np.concatenate([np.diff(tr.pixels, axis=0) for tr in tracks])
    print(f"{len(tracks)} tracks, median step {np.median(steps, axis=0)} m, expected {step_m}")
    np.testing.assert_allclose(np.median(steps, axis=0), step_m, atol=0.0005)
    np.testing.assert_allclose(np.median(pixel_steps, axis=0), [2.0, 0.0], atol=0.1)
    assert np.mean(np.abs(steps[:, 0] - step_m[0]) < 0.002) > 0.95
    # Depth is the plane's, 1 m, and pixels back-project to the points.
    assert np.all(np.abs(np.concatenate([tr.points[:, 2] for tr in tracks]) - 1.0) < 1e-3)
    tr = tracks[0]
    x, y, z = cam.back_project(float(tr.pixels[0, 0]), float(tr.pixels[0, 1]), float(tr.points[0, 2]))
    np.testing.assert_allclose([x, y, z], tr.points[0], atol=1e-6)


def test_max_width_tracks_shrunk_frames_in_the_input_pixels():
    # 400x300 frames with max_width 200: tracked as 200x150 (factor 2), so the 5-pixel grid is
    # 10 input pixels and the pixels still back-project to the points through the input camera.
    frames, cam, step_m = translating_plane(frames=8, width=400, height=300, shift_px=4)
    # realtime solves at the tracked size (fast at half of it, where this 2-pixel texture aliases).
    shrunk = kintraj.track(frames, flow_preset="realtime", length=5, max_width=200)
    full = kintraj.track(frames, flow_preset="realtime", length=5, max_width=0)
    assert len(shrunk) > 50 and len(full) > 3 * len(shrunk)
    for tracks in (shrunk, full):
        steps = np.concatenate([np.diff(tr.points, axis=0) for tr in tracks])
        np.testing.assert_allclose(np.median(steps, axis=0), step_m, atol=0.0005)
    assert max(float(tr.pixels[:, 0].max()) for tr in shrunk) > 300
    for tr in shrunk[:20]:
        x, y, z = cam.back_project(float(tr.pixels[0, 0]), float(tr.pixels[0, 1]), float(tr.points[0, 2]))
        np.testing.assert_allclose([x, y, z], tr.points[0], atol=1e-4)
    with pytest.raises(ValueError, match="max_width"):
        kintraj.track(frames, max_width=8)


def test_trajectory_views_share_memory_and_outlive_the_list():
    frames, _, _ = translating_plane(frames=17, shift_px=2)
    tracks = kintraj.track(frames, flow_preset="fast", length=15)
    tr = tracks[0]
    p = tr.points
    assert np.shares_memory(p, tr.points) and not p.flags["OWNDATA"]
    del tracks, tr
    assert p.shape == (16, 3) and np.all(np.isfinite(p))


def test_track_a_teddy_sequence_follows_the_baseline(tmp_path, teddy_dir):
    teddy_sequence(tmp_path, teddy_dir)
    seq = kintraj.read_sequence(tmp_path)
    tracks = kintraj.track(seq, flow_preset="balanced", length=1, stride_px=10)
    assert len(tracks) > 100 and all(tr.start_frame == 0 and len(tr) == 2 for tr in tracks)
    steps = np.array([tr.points[1] - tr.points[0] for tr in tracks])
    np.testing.assert_allclose(np.median(steps, axis=0), [-0.10, 0.0, 0.0], atol=0.005)


def test_track_arguments_are_checked():
    frames, _, _ = translating_plane(frames=3)
    with pytest.raises(ValueError, match="item 1 is a int, expected kintraj.Frame"):
        kintraj.track([frames[0], 3])
    with pytest.raises(ValueError, match="one-frame video"):
        kintraj.track(frames[:1])
    with pytest.raises(ValueError, match="unknown preset 'slow'"):
        kintraj.track(frames, flow_preset="slow")
    with pytest.raises(ValueError, match="length must be >= 0"):
        kintraj.track(frames, length=-1)


def line(n=20, step=(0.01, 0.0, 0.0), start=0):
    return kintraj.Trajectory(np.arange(n)[:, None] * np.array(step), start_frame=start)


def test_trajectory_from_numpy():
    tr = kintraj.Trajectory(np.zeros((5, 3), np.float32), pixels=np.ones((5, 2)), start_frame=3, id=9)
    assert (tr.id, tr.start_frame, tr.end_frame, len(tr)) == (9, 3, 8, 5)
    assert tr.points.dtype == np.float64 and np.all(tr.pixels == 1)
    with pytest.raises(ValueError, match=r"points: expected shape \(N, 3\), got \(5, 2\)"):
        kintraj.Trajectory(np.zeros((5, 2)))
    with pytest.raises(ValueError, match=r"pixels: expected shape \(5, 2\)"):
        kintraj.Trajectory(np.zeros((5, 3)), pixels=np.zeros((4, 2)))


def test_descriptor_of_a_straight_line():
    # 0.01 m per frame at 30 fps, unsmoothed: speed 0.3 m/s exactly, no spread, no turning.
    raw = kintraj.KinematicParams(fps=30.0, smoothing_sigma_frames=0.0)
    X = kintraj.descriptors([line(), line(n=3)], raw)
    assert X.shape == (1, 8) and X.dtype == np.float64  # the 3-point track is skipped
    assert len(kintraj.DESCRIPTOR_COLUMNS) == 8
    d = dict(zip(kintraj.DESCRIPTOR_COLUMNS, X[0]))
    assert d["speed_mean"] == pytest.approx(0.3, rel=1e-9)
    assert d["speed_std"] == pytest.approx(0.0, abs=1e-9)
    assert d["angle_std"] == pytest.approx(0.0, abs=1e-9)
    assert d["curvature_mean"] == pytest.approx(0.0, abs=1e-6)
    # The default smoothing (1.5 frames) slows the ends of a short track, never speeds it up.
    smoothed = kintraj.descriptors([line()])[0, 0]
    assert 0.25 < smoothed < 0.3
    # Twice as fast at the same frame rate: twice the speed.
    X2 = kintraj.descriptors([line(step=(0.02, 0, 0))], raw)
    assert X2[0, 0] == pytest.approx(2 * X[0, 0], rel=1e-6)
    # Windows of 10 frames every 5: (20 - 10) / 5 + 1 = 3 rows.
    assert kintraj.descriptors([line()], window=10, stride=5).shape == (3, 8)
    levels = kintraj.pyramid_descriptors([line(start=0), line(start=30)], levels=2)
    assert [m.shape[0] for m in levels] == [2, 1, 1]
    with pytest.raises(ValueError, match="item 0 is a ndarray, expected kintraj.Trajectory"):
        kintraj.descriptors([np.zeros((4, 3))])


def test_shape_descriptor_is_scale_invariant_and_depth_smoothing_keeps_lines():
    # A straight lateral line of 20 steps: each of the 5 segments (4 steps) is 1/5 of the path, along +x.
    X = kintraj.shape_descriptors([line(n=21), line(n=5)])
    assert X.shape == (1, 15)  # the 5-point track is too short for 5 segments
    assert np.allclose(X[0].reshape(5, 3), [[0.2, 0, 0]] * 5)
    # Scale invariance: the same path ten times larger has the same shape.
    assert np.allclose(kintraj.shape_descriptors([line(n=21, step=(0.1, 0, 0))]), X)
    # Depth smoothing: 1 cm of (seeded) depth noise on the line; smoothed, the shape is nearer the clean one.
    pts = np.arange(21)[:, None] * np.array([0.01, 0, 0]) + np.array([0, 0, 2.0])
    pts[:, 2] += np.random.default_rng(3).normal(0.0, 0.01, 21)
    noisy = [kintraj.Trajectory(pts)]
    raw = kintraj.shape_descriptors(noisy)
    smooth = kintraj.shape_descriptors(noisy, depth_sigma_frames=3.0)
    assert np.linalg.norm(smooth - X) < 0.5 * np.linalg.norm(raw - X)
    # The 8 scalars take the same option; lateral motion alone is unchanged by it.
    assert np.allclose(kintraj.descriptors([line()], depth_sigma_frames=3.0), kintraj.descriptors([line()]))
    with pytest.raises(ValueError, match="depth_sigma_frames must be >= 0"):
        kintraj.shape_descriptors([line()], depth_sigma_frames=-1.0)


def test_descriptor_of_a_circle_has_its_curvature():
    # A planar circle of radius 0.1 m: curvature 1 / r = 10 per metre, torsion 0.
    r, n = 0.1, 120
    a = np.linspace(0, 2 * np.pi, n)
    pts = np.c_[r * np.cos(a), r * np.sin(a), np.full(n, 1.5)]
    k = kintraj.KinematicParams(smoothing_sigma_frames=0.0, compress_tails=False)
    d = dict(zip(kintraj.DESCRIPTOR_COLUMNS, kintraj.descriptors([kintraj.Trajectory(pts)], k)[0]))
    assert d["curvature_mean"] == pytest.approx(1 / r, rel=0.02)
    assert abs(d["torsion_mean"]) < 0.5


def test_track_refuses_frames_of_two_cameras():
    frames, cam, _ = translating_plane(frames=3)
    other = kintraj.Camera(300.0, 300.0, cam.cx, cam.cy)
    odd = kintraj.Frame(frames[1].intensity, frames[1].depth, other)
    with pytest.raises(ValueError, match="track: frame 1 has another camera than frame 0"):
        kintraj.track([frames[0], odd, frames[2]])


def test_static_camera_tracks_a_moving_patch_at_its_speed():
    # A textured square at 1 m moves 2 px per frame over a static textured wall at 2 m.
    rng = np.random.default_rng(11)
    h, w, f_px, n = 120, 160, 200.0, 18
    wall = smooth_texture(rng, h, w)
    patch = smooth_texture(rng, 40, 40)
    cam = kintraj.Camera(f_px, f_px, (w - 1) / 2, (h - 1) / 2)
    frames = []
    for i in range(n):
        inten, depth = wall.copy(), np.full((h, w), 2.0, np.float32)
        x0 = 20 + 2 * i
        inten[40:80, x0:x0 + 40] = patch
        depth[40:80, x0:x0 + 40] = 1.0
        frames.append(kintraj.Frame(inten, depth, cam))
    tracks = kintraj.track(frames, flow_preset="fast", static_camera=True)
    assert len(tracks) > 5
    steps = np.concatenate([np.diff(tr.points, axis=0) for tr in tracks])
    np.testing.assert_allclose(np.median(steps, axis=0), [2 * 1.0 / f_px, 0, 0], atol=0.001)
    assert all(np.all(np.abs(tr.points[:, 2] - 1.0) < 0.05) for tr in tracks)  # on the patch, not the wall
    # The seed-pixel test (on by default with the static camera) keeps the moving tracks: the
    # patch leaves every seed pixel it covered.  Without it the tracker gives a superset.
    plain = kintraj.track(frames, flow_preset="fast", static_camera=True, seed_test=False)
    assert {tr.id for tr in tracks} <= {tr.id for tr in plain}
    assert len(tracks) >= 0.9 * len(plain)
