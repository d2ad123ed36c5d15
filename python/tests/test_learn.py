"""The bag-of-words classifier on seeded synthetic descriptor sets."""

import threading

import numpy as np
import pytest

import kintraj
from conftest import python_progress_during


def videos(rng, centre, n_videos, rows=40, dim=8):
    return [centre + rng.standard_normal((rows, dim)) for _ in range(n_videos)]


def two_classes(seed, n_videos):
    rng = np.random.default_rng(seed)
    a = videos(rng, np.zeros(8), n_videos)
    b = videos(rng, np.r_[np.full(4, 2.5), np.zeros(4)], n_videos)
    return a + b, ["still"] * n_videos + ["wave"] * n_videos


def small_model():
    return kintraj.BowClassifier(k=8, c_grid=[1.0, 10.0], seed=3)


def test_fit_predict_separates_two_classes(tmp_path):
    X, y = two_classes(0, 10)
    model = small_model().fit(X, y)
    assert model.class_names == ["still", "wave"]
    Xt, yt = two_classes(1, 8)
    pred = model.predict(Xt)
    assert pred.dtype == np.int64 and pred.shape == (16,)
    assert [model.class_names[i] for i in pred] == yt
    S = model.decision_function(Xt)
    assert S.shape == (16, 2) and np.all(np.argmax(S, axis=1) == pred)
    assert model.histogram(Xt[0]).shape == (1, 8)
    # Save and load: the same fitted numbers, the same predictions.
    model.save(tmp_path / "model.yml")
    again = kintraj.BowClassifier.load(tmp_path / "model.yml")
    assert again.fingerprint == model.fingerprint
    np.testing.assert_array_equal(again.predict(Xt), pred)


def test_fisher_encoding_separates_two_classes_and_round_trips(tmp_path):
    X, y = two_classes(0, 10)
    model = kintraj.BowClassifier(encoding="fisher", components=4, c_grid=[1.0, 10.0], seed=3).fit(X, y)
    Xt, yt = two_classes(1, 8)
    assert [model.class_names[i] for i in model.predict(Xt)] == yt
    h = model.histogram(Xt[0])
    assert h.shape == (1, 4 * (2 * 8 + 1))   # gradients for 4 Gaussians' weights, means and variances
    assert np.linalg.norm(h) == pytest.approx(1.0)
    model.save(tmp_path / "fisher.yml")
    again = kintraj.BowClassifier.load(tmp_path / "fisher.yml")
    assert again.fingerprint == model.fingerprint
    np.testing.assert_array_equal(again.predict(Xt), model.predict(Xt))
    with pytest.raises(ValueError, match="components must be >= 1"):
        kintraj.BowClassifier(encoding="fisher", components=0)


def test_fit_is_seeded():
    X, y = two_classes(0, 6)
    assert small_model().fit(X, y).fingerprint == small_model().fit(X, y).fingerprint


def test_integer_labels_and_channels():
    X, y = two_classes(0, 6)
    labels = [0 if l == "still" else 1 for l in y]
    model = small_model().fit([[x[:, :4], x[:, 4:]] for x in X], np.array(labels), class_names=["s", "w"])
    assert model.channel_count == 2 and model.class_names == ["s", "w"]
    Xt, yt = two_classes(2, 4)
    assert list(model.predict([[x[:, :4], x[:, 4:]] for x in Xt])) == [0] * 4 + [1] * 4


def test_classifier_errors_are_value_errors():
    X, y = two_classes(0, 4)
    with pytest.raises(ValueError, match="not fitted"):
        small_model().predict(X)
    with pytest.raises(ValueError, match="8 videos but 7 labels"):
        small_model().fit(X, y[:-1])
    bad = list(X)
    bad[3] = bad[3][:, :7]
    with pytest.raises(ValueError, match="video 3 channel 0 has 7 columns, expected 8"):
        small_model().fit(bad, y)
    model = small_model().fit(X, y)
    with pytest.raises(ValueError, match="video 0 channel 0 has 6 columns, expected 8"):
        model.predict([X[0][:, :6]])
    with pytest.raises(ValueError, match="video 1: expected a 2-D"):
        model.predict([X[0], X[1][0]])
    with pytest.raises(ValueError, match="the labels hold one class"):
        small_model().fit(X, ["still"] * len(X))
    with pytest.raises(ValueError, match=r"labels mix strings and other types \(label 1\)"):
        small_model().fit(X, ["still", 1] * 4)
    with pytest.raises(ValueError, match="labels must be ints or strings, label 0 is a float"):
        small_model().fit(X, [0.5] * len(X))
    with pytest.raises(ValueError, match="channel 0 has no descriptors in the training videos"):
        small_model().fit([np.zeros((0, 8))] * 4, [0, 1, 0, 1])
    with pytest.raises(ValueError, match="unknown kernel 'poly'"):
        kintraj.BowClassifier(kernel="poly")
    with pytest.raises(ValueError, match="kmeans_params: k must be >= 1"):
        kintraj.BowClassifier(k=0)
    with pytest.raises(kintraj.FileError, match="missing.yml"):
        kintraj.BowClassifier.load("missing.yml")


def test_fit_and_predict_release_the_gil():
    # The calls must last long enough (> 0.3 s) for the other thread to show progress: the
    # training set doubles until the fit does, however fast the machine.
    for per_class in (60, 120, 240, 480):
        X, y = two_classes(0, per_class)
        model = kintraj.BowClassifier(k=64, seed=1)
        elapsed, inside = python_progress_during(lambda: model.fit(X, y))
        if elapsed > 0.3:
            break
    print(f"another thread made {inside} progress stamps during a {elapsed * 1000:.0f} ms fit")
    assert elapsed > 0.3 and inside > 5
    for times in (20, 40, 80, 160):  # the videos `times` times over, until the predict lasts long enough
        Xt = X * times
        elapsed, inside = python_progress_during(lambda: model.predict(Xt))
        if elapsed > 0.3:
            break
    print(f"another thread made {inside} progress stamps during a {elapsed * 1000:.0f} ms predict")
    assert elapsed > 0.3 and inside > 5


def test_threads_predict_and_refit_one_model_safely():
    # Predictions from several threads at once equal the sequential ones; a refit in another
    # thread (with the same data and seed) waits for them and leaves the same model.
    X, y = two_classes(0, 10)
    Xt, _ = two_classes(1, 8)
    model = small_model().fit(X, y)
    expected = model.decision_function(Xt)
    fingerprint = model.fingerprint
    results, errors = [], []

    def predict():
        try:
            for _ in range(5):
                results.append(model.decision_function(Xt))
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    threads = [threading.Thread(target=predict) for _ in range(3)]
    threads.append(threading.Thread(target=lambda: model.fit(X, y)))
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert not errors and len(results) == 15
    for r in results:
        np.testing.assert_array_equal(r, expected)
    assert model.fingerprint == fingerprint


def test_mirror_copies_teach_the_other_hand_and_select_reads_the_groups():
    # 2-D descriptors whose x a mirror negates: class "a" of a left-handed person sits where no
    # right-handed class does.
    rng = np.random.default_rng(5)
    centres = {"a": (1.0, 0.0), "b": (0.0, 1.0), "c": (0.0, -1.0)}

    def person(left, n=3):
        X, y = [], []
        for name, (cx, cy) in centres.items():
            for _ in range(n):
                X.append(np.c_[(-cx if left else cx) + 0.15 * rng.standard_normal(25), cy + 0.15 * rng.standard_normal(25)])
                y.append(name)
        return X, y

    parity = [np.array([-1.0, 1.0])]
    train = [person(False) for _ in range(3)]
    X = sum((p[0] for p in train), [])
    y = sum((p[1] for p in train), [])
    Xl, yl = person(True)
    kw = dict(k=8, encoding="soft", c_grid=[1.0, 100.0], seed=3, restarts=1)
    on = kintraj.BowClassifier(mirror="on", mirror_parity=parity, **kw).fit(X, y)
    off = kintraj.BowClassifier(**kw).fit(X, y)
    assert on.mirrored and not off.mirrored
    right = lambda m: sum(m.class_names[i] == t for i, t in zip(m.predict(Xl), yl))
    assert right(on) == 9 and right(off) <= 6
    # select: one left-handed person among four; the groups are the subjects
    groups = ["r0"] * 9 + ["r1"] * 9 + ["r2"] * 9 + ["l"] * 9
    sel = kintraj.BowClassifier(mirror="select", mirror_parity=parity, **kw).fit(X + Xl, y + yl, groups=groups)
    assert sel.mirrored
    assert sel.notes[-1].startswith("mirror copies on: leave-one-group-out over 4 groups")
    with pytest.raises(ValueError, match="needs the training videos' groups"):
        kintraj.BowClassifier(mirror="select", mirror_parity=parity, **kw).fit(X, y)
    with pytest.raises(ValueError, match="needs mirror_parity"):
        kintraj.BowClassifier(mirror="on")
    with pytest.raises(ValueError, match="unknown mirror mode"):
        kintraj.BowClassifier(mirror="both", mirror_parity=parity)


def test_mirror_parity_of_the_dense_descriptor():
    p = kintraj.mirror_parity()
    assert len(p) == 1 and p[0].shape == (23,)
    negated = set(np.flatnonzero(p[0] < 0))
    assert negated == {6, 8, 11, 14, 17, 20}   # the torsion mean; the x of the five shape steps
    assert len(kintraj.mirror_parity("kin", pyramid=2)) == 3
    assert kintraj.mirror_parity("kin,shape") is None
    assert kintraj.mirror_parity("kin", channels="0-3/4-7") is None
