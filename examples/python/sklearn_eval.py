#!/usr/bin/env python3
"""Gesture recognition with scikit-learn on descriptors extracted by kintraj.

    kintraj_gesture extract --dataset manifest.csv --out DIR
    python3 examples/python/sklearn_eval.py DIR [--codebook K] [--sample N] [--seed S]

Reads the extraction folder (kintraj.read_extracted: the index and one .npy per video,
docs/formats.md), then per fold of scikit-learn's GroupKFold over the subjects (one fold per
subject: leave-one-subject-out, the protocol of `kintraj_gesture eval`):
  1. per channel, standardise the training descriptors and fit k-means (MiniBatchKMeans) on
     a seeded sample of at most --sample of them (k = --codebook, default 250 as the dense
     preset's codebook);
  2. each video becomes its bag of words: per channel the L1-normalised histogram of its
     descriptors' nearest words, the channels side by side;
  3. an SVM with the exponential chi2 kernel (gamma = 1 / the mean chi2 distance of the
     training histograms), C chosen by an inner GroupKFold over the training subjects.
Prints the accuracy over all test videos and per subject.  The same steps as the library's
classifier (learn::bow_classifier), with scikit-learn's k-means and SVM, so the accuracy is
close to `kintraj_gesture eval --extracted DIR`'s but not equal (other codebooks).
Needs numpy and scikit-learn (Debian: python3-sklearn) and the kintraj package on PYTHONPATH
(only its numpy reader, kintraj/features.py, is used).
"""
import argparse
import sys

import numpy as np


def bag_of_words(videos, models, k):
    """(videos, channels * k) L1-normalised histograms of the videos' descriptors."""
    H = np.zeros((len(videos), len(models) * k))
    for i, channels in enumerate(videos):
        for c, (scaler, km) in enumerate(models):
            x = channels[c]
            if len(x):
                words = km.predict(scaler.transform(x))
                H[i, c * k:(c + 1) * k] = np.bincount(words, minlength=k) / len(words)
    return H


def chi2_distance(A, B):
    """sum_i (a_i - b_i)^2 / (a_i + b_i) for every pair of rows (0 / 0 = 0)."""
    s = A[:, None, :] + B[None, :, :]
    d = (A[:, None, :] - B[None, :, :]) ** 2
    return np.divide(d, s, out=np.zeros_like(d), where=s > 0).sum(axis=2)


def evaluate(videos, y, groups, codebook=250, sample=20000, seed=1, c_grid=(0.1, 1, 10, 100, 1000)):
    """Leave-one-subject-out accuracy of BoW + chi2 SVM; returns (accuracy, per-subject dict,
    predictions in the order of `y`)."""
    from sklearn.cluster import MiniBatchKMeans
    from sklearn.model_selection import GridSearchCV, GroupKFold
    from sklearn.preprocessing import StandardScaler
    from sklearn.svm import SVC

    y, groups = np.asarray(y), np.asarray(groups)
    n_channels = len(videos[0])
    predicted = np.empty(len(y), dtype=y.dtype)
    rng = np.random.default_rng(seed)
    for train, test in GroupKFold(n_splits=len(set(groups))).split(videos, y, groups):
        models = []
        for c in range(n_channels):
            x = np.vstack([videos[i][c] for i in train])
            scaler = StandardScaler().fit(x)
            pick = rng.choice(len(x), size=min(sample, len(x)), replace=False)
            k = min(codebook, len(pick))
            km = MiniBatchKMeans(n_clusters=k, random_state=seed, n_init=3, batch_size=2048).fit(scaler.transform(x[pick]))
            models.append((scaler, km))
        k = models[0][1].n_clusters
        Htr, Hte = bag_of_words([videos[i] for i in train], models, k), bag_of_words([videos[i] for i in test], models, k)
        Dtr = chi2_distance(Htr, Htr)
        gamma = 1.0 / max(Dtr[np.triu_indices(len(Htr), 1)].mean(), 1e-12)
        Ktr, Kte = np.exp(-gamma * Dtr), np.exp(-gamma * chi2_distance(Hte, Htr))
        inner = len(set(groups[train]))
        if inner >= 2 and len(c_grid) > 1:
            search = GridSearchCV(SVC(kernel="precomputed"), {"C": list(c_grid)}, cv=GroupKFold(n_splits=inner))
            svm = search.fit(Ktr, y[train], groups=groups[train]).best_estimator_
        else:
            svm = SVC(kernel="precomputed", C=c_grid[0]).fit(Ktr, y[train])
        predicted[test] = svm.predict(Kte)
    right = predicted == y
    per_subject = {g: float(right[groups == g].mean()) for g in sorted(set(groups))}
    return float(right.mean()), per_subject, predicted


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("folder", help="an extraction folder (kintraj_gesture extract --out)")
    p.add_argument("--codebook", type=int, default=250, help="words per channel (default 250: the dense preset's)")
    p.add_argument("--sample", type=int, default=20000, help="descriptors k-means is fitted on, per channel (default 20000)")
    p.add_argument("--seed", type=int, default=1, help="seed of the sample and of k-means (default 1)")
    a = p.parse_args(argv)
    if a.codebook < 1 or a.sample < 1:
        p.error("--codebook and --sample must be positive")
    from kintraj.features import read_extracted

    videos, y, groups, failed = read_extracted(a.folder, split_channels=True)
    for video, error in failed:
        print(f"sklearn_eval: warning: {video}: left out (extraction failed: {error})", file=sys.stderr)
    if len(set(groups)) < 2 or len(set(y)) < 2:
        print("sklearn_eval: needs at least two subjects and two gestures", file=sys.stderr)
        return 2
    accuracy, per_subject, _ = evaluate(videos, y, groups, a.codebook, a.sample, a.seed)
    print(f"{len(y)} videos, {len(set(y))} gestures, {len(per_subject)} subjects, "
          f"{sum(len(x) for v in videos for x in v)} descriptors")
    for g, acc in per_subject.items():
        print(f"  subject {g}: {100 * acc:.1f}%")
    print(f"leave-one-subject-out accuracy (GroupKFold): {100 * accuracy:.1f}%")
    return 0


if __name__ == "__main__":
    sys.exit(main())
