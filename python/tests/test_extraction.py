"""kintraj.extract_video against `kintraj_gesture extract`, kintraj.read_extracted on a real
extraction folder, and examples/python/sklearn_eval.py against `kintraj_gesture eval`, on a
small rendered dataset (kintraj_synth: 3 subjects x 3 gestures x 2 repetitions)."""
import csv
import json
import os
import re
import subprocess
import sys
import time

import numpy as np
import pytest

import kintraj
from conftest import SOURCE_DIR, python_progress_during

GESTURES = ("ring", "push", "flexion")


def program(name):
    p = os.environ.get(f"KINTRAJ_PROGRAM_{name.upper()}")
    if not p or not os.path.exists(p):
        pytest.skip(f"SKIPPED: kintraj_{name} not built (KINTRAJ_PROGRAM_{name.upper()} unset)")
    return p


def run(*cmd):
    r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, f"{cmd}: exit {r.returncode}\n{r.stdout}\n{r.stderr}"
    return r.stdout


@pytest.fixture(scope="module")
def extracted(tmp_path_factory):
    """The rendered dataset, its manifest rows and its extraction folder (kintraj_gesture
    extract with the defaults: the dense preset, the library's tracker)."""
    gesture, synth = program("gesture"), program("synth")
    root = tmp_path_factory.mktemp("extraction")
    data, out = root / "data", root / "x"
    t0 = time.perf_counter()
    run(synth, "--out", data, "--subjects", 3, "--reps", 2, "--gestures", ",".join(GESTURES), "--size", "160x120",
        "--seed", 5)
    run(gesture, "extract", "--dataset", data / "manifest.csv", "--out", out, "--jobs", 2)
    with open(data / "manifest.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    print(f"rendered and extracted {len(rows)} videos in {time.perf_counter() - t0:.1f} s")
    return data, out, rows


def index_rows(folder):
    with open(folder / "index.csv", newline="") as f:
        return list(csv.DictReader(f))


def test_extract_video_equals_the_file_kintraj_gesture_extract_wrote(extracted):
    data, out, rows = extracted
    index = {r["video"]: r for r in index_rows(out)}
    for row in rows[:2] + rows[-1:]:
        video = data / row["sequence"]
        assert kintraj.extraction_settings(video) == (out / "settings.txt").read_text()
        got = kintraj.extract_video(video)
        r = index[row["sequence"]]
        a = np.load(out / r["file"])
        assert len(got) == int(r["channels"]) == 1
        assert sum(len(c) for c in got) == int(r["descriptors"]) > 0
        for c, x in enumerate(got):
            assert x.dtype == np.float64 and x.shape[1] == 23  # dense: 8 kinematic + 15 tshape
            np.testing.assert_array_equal(x, a[a[:, 0] == c, 1:])  # same numbers, bit for bit


def test_extract_video_settings_follow_the_preset_and_reach_the_numbers(extracted):
    data, _, rows = extracted
    video = data / rows[0]["sequence"]
    paper = kintraj.extract_video(video, feature_preset="paper")
    assert paper[0].shape[1] == 8
    assert "feat=" not in kintraj.extraction_settings(video, feature_preset="paper")
    assert "zsigma=3" in kintraj.extraction_settings(video)
    assert "fps=15" in kintraj.extraction_settings(video, fps=15)


def test_extract_video_releases_the_gil(extracted):
    data, _, rows = extracted
    video = data / rows[0]["sequence"]
    took, inside = python_progress_during(lambda: kintraj.extract_video(video, flow_preset="balanced"))
    assert took > 0.3, f"the call took only {took:.3f} s: too short to tell"
    assert inside > 0


def test_extract_video_bad_input_names_the_file(extracted, tmp_path):
    missing = tmp_path / "no_such_video"
    with pytest.raises(kintraj.FileError, match="no_such_video: video not found") as e:
        kintraj.extract_video(missing)
    assert e.value.path == str(missing)
    data, _, rows = extracted
    # A sequence whose second colour frame is not an image: the error names that file.
    import shutil
    bad = tmp_path / "bad"
    shutil.copytree(data / rows[0]["sequence"], bad)
    shutil.copy(data / "camera.yaml", bad / "camera.yaml")
    frame = sorted((bad / "rgb").iterdir())[1]
    frame.write_bytes(b"not a png")
    with pytest.raises(kintraj.FileError) as e:
        kintraj.extract_video(bad)
    assert frame.name in str(e.value)
    with pytest.raises(ValueError, match="feature preset 'dance'"):
        kintraj.extract_video(data / rows[0]["sequence"], feature_preset="dance")
    with pytest.raises(ValueError, match="unknown feature 'speed'"):
        kintraj.extract_video(data / rows[0]["sequence"], features="kin,speed")


def test_read_extracted_gives_every_descriptor_with_labels_and_subjects(extracted):
    _, out, rows = extracted
    X, y, groups, failed = kintraj.read_extracted(out)
    index = index_rows(out)
    assert failed == []
    assert sum(len(x) for x in X) == sum(int(r["descriptors"]) for r in index)
    assert [len(x) for x in X] == [int(r["descriptors"]) for r in index]
    assert y == [r["gesture"] for r in rows] and groups == [r["subject"] for r in rows]
    assert sorted(set(groups)) == ["s01", "s02", "s03"]
    Xc, _, _, _ = kintraj.read_extracted(out, split_channels=True)
    assert all(len(v) == 1 for v in Xc)
    for v, x in zip(Xc, X):
        np.testing.assert_array_equal(v[0], x)


def test_read_extracted_names_a_missing_descriptor_file(extracted, tmp_path):
    import shutil
    _, out, _ = extracted
    copy = tmp_path / "x"
    shutil.copytree(out, copy)
    victim = index_rows(copy)[1]["file"]
    (copy / victim).unlink()
    with pytest.raises(FileNotFoundError, match=re.escape(victim)):
        kintraj.read_extracted(copy)


def test_sklearn_example_is_well_above_chance_as_kintraj_gesture_eval(extracted):
    pytest.importorskip("sklearn", reason="SKIPPED: python3 has no scikit-learn (Debian: python3-sklearn)")
    gesture = program("gesture")
    _, out, rows = extracted
    chance = 1 / len(GESTURES)
    report = out.parent / "report"
    run(gesture, "eval", "--extracted", out, "--report", report)
    ours = json.loads((report / "report.json").read_text())["accuracy"]
    env = dict(os.environ)
    assert ours >= chance + 0.3
    for encoding in ("bow", "fisher"):
        t1 = time.perf_counter()
        r = subprocess.run([sys.executable, str(SOURCE_DIR / "examples" / "python" / "sklearn_eval.py"), str(out),
                            "--encoding", encoding], capture_output=True, text=True, timeout=300, env=env)
        t2 = time.perf_counter()
        assert r.returncode == 0, r.stderr
        m = re.search(r"leave-one-subject-out accuracy \(GroupKFold\): ([0-9.]+)%", r.stdout)
        assert m, r.stdout
        theirs = float(m.group(1)) / 100
        assert f"{len(rows)} videos, {len(GESTURES)} gestures, 3 subjects" in r.stdout
        # Different codebooks (OpenCV's k-means vs scikit-learn's MiniBatchKMeans or a GMM) and
        # SVMs: not equal, but far from chance.  Fisher vectors of 16 Gaussians are 736 numbers
        # learnt from 12 training videos here (measured 61.1%, 11 of 18): the end-to-end check
        # that they learn at all (a broken encoding stays near chance), 20 points above it.
        print(f"accuracy: kintraj_gesture eval {100 * ours:.1f}%, sklearn_eval.py --encoding {encoding} "
              f"{100 * theirs:.1f}% ({t2 - t1:.1f} s), chance {100 * chance:.1f}%")
        assert theirs >= chance + (0.3 if encoding == "bow" else 0.2)


def _example_module(name):
    """examples/python/NAME.py as a module (the examples are scripts, not a package)."""
    import importlib.util
    spec = importlib.util.spec_from_file_location(name, SOURCE_DIR / "examples" / "python" / f"{name}.py")
    m = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(m)
    return m


def test_sklearn_example_fisher_vector_laws():
    m = _example_module("sklearn_eval")
    rng = np.random.default_rng(3)
    K, d = 3, 4
    w = np.array([0.5, 0.3, 0.2])
    mu = rng.normal(size=(K, d)) * 3
    var = rng.uniform(0.5, 2.0, size=(K, d))
    Z = rng.normal(size=(40, d))
    f = m.fisher_vector(w, mu, var, Z)
    # 2 K d numbers, unit norm, independent of the descriptors' order; no descriptors: zero.
    assert f.shape == (2 * K * d,)
    assert np.linalg.norm(f) == pytest.approx(1.0)
    np.testing.assert_allclose(m.fisher_vector(w, mu, var, Z[rng.permutation(len(Z))]), f, atol=1e-12)
    assert not m.fisher_vector(w, mu, var, np.zeros((0, d))).any()
    # Known answer, one Gaussian in 1-D (posteriors 1): u = mean(e), v = mean(e^2 - 1) / sqrt 2
    # with e = (z - mu) / sigma, then sign-sqrt and L2 (alpha 1: L2 only).
    z = np.array([[1.0], [3.0], [4.0]])
    e = (z[:, 0] - 2.0) / 2.0
    raw = np.array([e.mean(), (e ** 2 - 1).mean() / np.sqrt(2)])
    np.testing.assert_allclose(m.fisher_vector(np.array([1.0]), np.array([[2.0]]), np.array([[4.0]]), z, alpha=1.0),
                               raw / np.linalg.norm(raw), atol=1e-12)
    # The score of the model's own samples has mean zero: for many draws from the GMM both
    # gradients vanish (a wrong posterior or variance term does not: sigma for sigma^2 in e
    # gives |v| near 0.5), and samples shifted by +0.5 give positive mean gradients.
    labels = rng.choice(K, size=50000, p=w)
    S = mu[labels] + rng.normal(size=(50000, d)) * np.sqrt(var[labels])
    U, V = m.fisher_gradients(w, mu, var, S)
    assert np.abs(U).max() < 0.03 and np.abs(V).max() < 0.03
    U, _ = m.fisher_gradients(w, mu, var, S + 0.5)
    assert (U > 0.1).all()


def test_sklearn_example_vlad_laws():
    m = _example_module("sklearn_eval")
    rng = np.random.default_rng(4)
    C = rng.normal(size=(5, 3)) * 4
    Z = rng.normal(size=(30, 3)) * 4
    v = m.vlad(C, Z)
    assert v.shape == (15,)
    assert np.linalg.norm(v) == pytest.approx(1.0)
    np.testing.assert_allclose(m.vlad(C, Z[::-1]), v, atol=1e-12)
    # Descriptors on their words leave no residual: the zero vector, as for no descriptors.
    assert not m.vlad(C, np.repeat(C, 2, axis=0)).any()
    assert not m.vlad(C, np.zeros((0, 3))).any()
    # Intra-normalisation: every word with descriptors weighs the same, however many it has.
    one = np.vstack([C[0] + [1.0, 0, 0]] * 50 + [C[1] + [0, 1.0, 0]])
    blocks = np.abs(m.vlad(C, one, alpha=1.0)).reshape(5, 3).sum(axis=1)
    assert blocks[0] == pytest.approx(blocks[1])


def test_sklearn_example_soft_histogram_tends_to_the_hard_one():
    m = _example_module("sklearn_eval")
    rng = np.random.default_rng(5)
    C = rng.normal(size=(6, 2)) * 3
    Z = rng.normal(size=(25, 2)) * 3
    h = m.soft_histogram(C, Z, sigma=1.0)
    assert h.sum() == pytest.approx(1.0) and (h >= 0).all()
    hard = np.bincount(((Z[:, None] - C[None]) ** 2).sum(axis=2).argmin(axis=1), minlength=6) / 25
    np.testing.assert_allclose(m.soft_histogram(C, Z, sigma=1e-3), hard, atol=1e-9)


def test_dask_extract_gives_the_program_the_submitters_environment():
    m = _example_module("dask_extract")
    worker = {"PATH": "/usr/bin", "MALLOC_TRIM_THRESHOLD_": "65536", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
    env = m.program_environ(worker, {"MALLOC_TRIM_THRESHOLD_": None, "OMP_NUM_THREADS": "4", "MKL_NUM_THREADS": None,
                                     "OPENBLAS_NUM_THREADS": None})
    assert env == {"PATH": "/usr/bin", "OMP_NUM_THREADS": "4"}
    assert worker["MALLOC_TRIM_THRESHOLD_"] == "65536"  # the worker's own environment is left alone
    assert set(m.submitter_environ()) == set(m.DASK_WORKER_ENVIRON)


def test_dask_extract_runs_the_program_without_the_dask_worker_presets(tmp_path):
    # A LocalCluster's nannies set MALLOC_TRIM_THRESHOLD_=65536 and OMP_NUM_THREADS=1 in their
    # workers (and in this process); the program must see this process's values from before.
    pytest.importorskip("distributed", reason="SKIPPED: python3-distributed is not installed")
    fake = tmp_path / "fake_gesture.sh"
    fake.write_text('#!/bin/sh\n# extract --dataset M --out O --shard I/N --jobs J\n'
                    'env > "$5/env_$(echo "$7" | cut -d/ -f1)"\ntouch "$5/index.csv"\necho ok\n')
    fake.chmod(0o755)
    manifest = tmp_path / "manifest.csv"
    manifest.write_text("path,label,subject\n")
    out = tmp_path / "out"
    out.mkdir()
    before = {k: os.environ.get(k) for k in ("MALLOC_TRIM_THRESHOLD_", "OMP_NUM_THREADS")}
    r = subprocess.run([sys.executable, str(SOURCE_DIR / "examples" / "python" / "dask_extract.py"), str(manifest),
                        str(out), "--workers", "2", "--shards", "2", "--program", str(fake)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    for shard in (0, 1):
        seen = dict(line.split("=", 1) for line in (out / f"env_{shard}").read_text().splitlines() if "=" in line)
        for k, v in before.items():
            assert seen.get(k) == v, f"shard {shard}: {k} = {seen.get(k)!r}, the submitter had {v!r}"
