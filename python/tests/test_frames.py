"""Cameras, frames from files and from numpy arrays (views, validation), images, sequences."""

import shutil

import numpy as np
import pytest

import kintraj
from conftest import teddy_sequence


def test_camera_validates_and_round_trips(tmp_path):
    cam = kintraj.Camera(500.0, 501.0, 319.5, 239.5, 5000.0)
    assert (cam.fx, cam.fy, cam.cx, cam.cy, cam.depth_scale) == (500.0, 501.0, 319.5, 239.5, 5000.0)
    u, v = cam.project(*cam.back_project(100.0, 50.0, 2.0))
    assert u == pytest.approx(100.0) and v == pytest.approx(50.0)
    kintraj.write_camera(tmp_path / "camera.yaml", cam)
    assert kintraj.read_camera(tmp_path / "camera.yaml") == cam
    with pytest.raises(ValueError, match="focal lengths must be finite and > 0"):
        kintraj.Camera(0.0, 500.0, 1.0, 1.0)


def test_read_frame_gives_float32_views(teddy):
    cam, t, _ = teddy
    assert t.shape == (375, 450) and t.camera == cam
    for plane in (t.intensity, t.depth):
        assert plane.dtype == np.float32 and plane.shape == (375, 450)
        assert not plane.flags["OWNDATA"]  # a view of the frame, not a copy
    assert np.shares_memory(t.depth, t.depth)  # two accesses see the same memory
    z = t.depth
    assert np.nanmin(z) > 0.8 and np.nanmax(z) < 3.7  # Z = f B / d: 0.85-3.6 m (data README)
    assert 0.0 <= np.min(t.intensity) and np.max(t.intensity) <= 1.0
    assert t.colour.shape == (375, 450, 3) and t.colour.dtype == np.uint8
    assert t.valid_depth_count() == np.count_nonzero(~np.isnan(z))


def test_writes_through_a_view_are_seen_by_the_frame(teddy_dir):
    cam = kintraj.read_camera(teddy_dir / "camera.yaml")
    f = kintraj.read_frame(teddy_dir / "rgb1.png", teddy_dir / "depth1.png", cam)
    f.depth[10, 20] = 1.2345
    assert f.depth[10, 20] == np.float32(1.2345)
    d = f.depth
    del f  # the view keeps the frame alive
    assert d[10, 20] == np.float32(1.2345)


def test_frame_from_numpy_shares_memory():
    cam = kintraj.Camera(100.0, 100.0, 15.5, 11.5)
    i = np.full((24, 32), 0.5, np.float32)
    z = np.full((24, 32), 2.0, np.float32)
    f = kintraj.Frame(i, z, cam)
    assert not f.owns_memory
    assert np.shares_memory(f.intensity, i) and np.shares_memory(f.depth, z)
    i[3, 4] = 0.75
    assert f.intensity[3, 4] == np.float32(0.75)
    # Rows with padding (a slice of a wider array) are still viewed, not copied.
    wide = np.full((24, 40), 0.25, np.float32)
    g = kintraj.Frame(wide[:, 4:36], z, cam)
    assert np.shares_memory(g.intensity, wide) and g.intensity.shape == (24, 32)
    # Columns that are not packed cannot be viewed: a copy with the same values.
    h = kintraj.Frame(wide[:, ::2], np.full((24, 20), 1.0, np.float32), cam)
    assert not np.shares_memory(h.intensity, wide) and np.all(h.intensity == 0.25)


def test_colour_from_numpy_is_viewed_in_rgb_order():
    cam = kintraj.Camera(100.0, 100.0, 15.5, 11.5)
    rgb = np.zeros((24, 32, 3), np.uint8)
    rgb[..., 0] = 200  # red
    f = kintraj.Frame(np.full((24, 32), 0.5, np.float32), np.full((24, 32), 2.0, np.float32), cam, colour=rgb)
    assert np.shares_memory(f.colour, rgb) and f.colour.shape == (24, 32, 3)
    assert f.colour[0, 0].tolist() == [200, 0, 0]
    with pytest.raises(ValueError, match=r"colour: expected shape \(H, W, 3\), got \(24, 32, 4\)"):
        kintraj.Frame(f.intensity, f.depth, cam, colour=np.zeros((24, 32, 4), np.uint8))
    with pytest.raises(ValueError, match="colour is 16x24 but intensity is 32x24"):
        kintraj.Frame(f.intensity, f.depth, cam, colour=np.zeros((24, 16, 3), np.uint8))


def test_read_only_arrays_give_read_only_views():
    cam = kintraj.Camera(100.0, 100.0, 15.5, 11.5)
    i = np.full((24, 32), 0.5, np.float32)
    i.setflags(write=False)
    f = kintraj.Frame(i, np.full((24, 32), 2.0, np.float32), cam)
    assert not f.intensity.flags.writeable


@pytest.mark.parametrize("intensity, depth, message", [
    (np.zeros((24, 32)), np.ones((24, 32), np.float32), "intensity: expected dtype float32, got float64"),
    (np.zeros((24, 32), np.float32), np.ones((24, 32), np.uint16), "depth: expected dtype float32, got uint16"),
    (np.zeros(24, np.float32), np.ones((24, 32), np.float32), r"intensity: expected shape \(H, W\), got \(24,\)"),
    (np.zeros((24, 32), np.float32), np.ones((24, 30), np.float32), "intensity is 32x24 but depth is 30x24"),
    (np.zeros((24, 32), np.float32), np.zeros((24, 32), np.float32), "depth must be > 0 and finite, or NaN"),
    (np.full((24, 32), 2.0, np.float32), np.ones((24, 32), np.float32), r"intensity outside \[0, 1\]"),
    ([[0.5]], np.ones((1, 1), np.float32), "intensity: expected a numpy array, got list"),
])
def test_bad_frame_arrays_raise_value_error(intensity, depth, message):
    cam = kintraj.Camera(100.0, 100.0, 15.5, 11.5)
    with pytest.raises(ValueError, match=message):
        kintraj.Frame(intensity, depth, cam)


def test_frame_from_sensor_arrays_matches_read_frame(teddy_dir, teddy):
    cam, t, _ = teddy
    rgb = kintraj.read_image(teddy_dir / "rgb1.png")
    depth = kintraj.read_image(teddy_dir / "depth1.png")
    assert rgb.shape == (375, 450, 3) and rgb.dtype == np.uint8 and depth.dtype == np.uint16
    f = kintraj.Frame.from_sensor(rgb, depth, cam)
    np.testing.assert_array_equal(f.intensity, t.intensity)
    np.testing.assert_array_equal(f.depth, t.depth)
    np.testing.assert_array_equal(f.colour, t.colour)  # RGB order both ways
    with pytest.raises(ValueError, match="depth: expected dtype uint16"):
        kintraj.Frame.from_sensor(rgb, depth.astype(np.float32), cam)


def test_missing_files_raise_os_error_naming_the_file(teddy_dir):
    cam = kintraj.read_camera(teddy_dir / "camera.yaml")
    missing = teddy_dir / "no_such_rgb.png"
    with pytest.raises(OSError) as e:
        kintraj.read_frame(missing, teddy_dir / "depth1.png", cam)
    assert isinstance(e.value, kintraj.FileError)
    assert str(e.value) == f"{missing}: file not found"
    assert e.value.path == str(missing)
    with pytest.raises(kintraj.FileError, match="no_camera.yaml"):
        kintraj.read_camera(teddy_dir / "no_camera.yaml")
    with pytest.raises(OSError, match="not an RGB-D sequence"):
        kintraj.read_sequence(teddy_dir)


def test_read_sequence_reads_frames_on_demand(tmp_path, teddy_dir, teddy):
    _, t, t1 = teddy
    teddy_sequence(tmp_path, teddy_dir)
    seq = kintraj.read_sequence(tmp_path, fps=10.0)
    assert len(seq) == 2 and seq.camera == t.camera
    assert seq.timestamps == [0.0, 0.1]
    np.testing.assert_array_equal(seq[0].depth, t.depth)
    np.testing.assert_array_equal(seq[-1].intensity, t1.intensity)
    assert [f.shape for f in seq] == [(375, 450)] * 2
    with pytest.raises(IndexError):
        seq[2]


def test_a_sequence_without_camera_yaml_needs_a_camera_or_a_sensor(tmp_path, teddy_dir):
    seq_dir = teddy_sequence(tmp_path / "data" / "s1" / "r0", teddy_dir, camera=False)
    if not any((p / "camera.yaml").exists() for p in seq_dir.parents):
        with pytest.raises(kintraj.FileError, match="no camera.yaml"):
            kintraj.read_sequence(seq_dir)
    # Teddy is 450x375, not a scaled 640x480 image: the Kinect defaults do not fit it.
    with pytest.raises(kintraj.FileError, match="450x375"):
        kintraj.read_sequence(seq_dir, sensor="kinect-v1")
    # One camera.yaml with the frame rate at the dataset's root serves the folders below it.
    cam = kintraj.read_camera(teddy_dir / "camera.yaml")
    with open(teddy_dir / "camera.yaml") as f:
        text = f.read()
    (tmp_path / "data" / "camera.yaml").write_text(text.rstrip() + "\nfps: 10.\n")
    seq = kintraj.read_sequence(seq_dir)
    assert seq.camera == cam and seq.fps == 10.0 and seq.timestamps == [0.0, 0.1]
    assert "camera.yaml" in seq.setup and "10 fps (camera.yaml)" in seq.setup


def test_threads_read_one_sequence_at_once(tmp_path, teddy_dir, teddy):
    import threading
    _, t, t1 = teddy
    for sub in ("rgb", "depth"):
        (tmp_path / sub).mkdir()
    for k in range(6):
        i = 1 + k % 2
        shutil.copy(teddy_dir / f"rgb{i}.png", tmp_path / "rgb" / f"{k:06d}.png")
        shutil.copy(teddy_dir / f"depth{i}.png", tmp_path / "depth" / f"{k:06d}.png")
    seq = kintraj.read_sequence(tmp_path, camera=t.camera)
    got = {}

    def read(k):
        got[k] = seq[k]

    threads = [threading.Thread(target=read, args=(k,)) for k in range(6)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    for k in range(6):
        np.testing.assert_array_equal(got[k].depth, (t if k % 2 == 0 else t1).depth)


def test_flipped_and_strided_arrays_are_copied_with_their_values():
    cam = kintraj.Camera(100.0, 100.0, 15.5, 11.5)
    rng = np.random.default_rng(5)
    i = rng.random((24, 32)).astype(np.float32)
    z = (1 + rng.random((24, 32))).astype(np.float32)
    f = kintraj.Frame(i[::-1], z.T.copy().T, cam)  # negative row stride; Fortran order
    assert not np.shares_memory(f.intensity, i)
    np.testing.assert_array_equal(f.intensity, i[::-1])
    np.testing.assert_array_equal(f.depth, z)
