#!/usr/bin/env python3
"""Gesture recognition with scikit-learn on descriptors extracted by kintraj.

    kintraj_gesture extract --dataset manifest.csv --out DIR
    python3 examples/python/sklearn_eval.py DIR [--encoding bow|soft|fisher|vlad] [--codebook K]
                                             [--components K] [--sample N] [--seed S]

Reads the extraction folder (kintraj.read_extracted: the index and one .npy per video,
docs/formats.md), then per fold of scikit-learn's GroupKFold over the subjects (one fold per
subject: leave-one-subject-out, the protocol of `kintraj_gesture eval`):
  1. per channel, standardise the training descriptors and fit k-means (MiniBatchKMeans) on
     a seeded sample of at most --sample of them (k = --codebook, default 250 as the dense
     preset's codebook);
  2. each video becomes its bag of words: per channel the L1-normalised histogram of its
     descriptors' nearest words (--encoding bow), or of their kernel-codebook weights (soft:
     sigma = 1 standardised unit, as the library's --encoding soft), the channels side by side;
  3. an SVM with the exponential chi2 kernel (gamma = 1 / the mean chi2 distance of the
     training histograms), C chosen by an inner GroupKFold over the training subjects.
--encoding fisher (a diagonal GMM of --components Gaussians instead of k-means; the improved
Fisher vector of Perronnin, Sanchez and Mensink, ECCV 2010: the gradients with respect to the
means and variances, power- then L2-normalised) and vlad (k-means of --components words; the
residuals' sums per word, each L2-normalised (intra-normalisation, Arandjelovic and Zisserman
2013), then power and L2) use a linear kernel instead; channels are concatenated, each
weighted 1 / sqrt(channels) so the video's vector keeps unit norm.
Prints the accuracy over all test videos and per subject.  The same steps as the library's
classifier (learn::bow_classifier), with scikit-learn's k-means and SVM, so the accuracy is
close to `kintraj_gesture eval --extracted DIR`'s but not equal (other codebooks).
Needs numpy and scikit-learn (Debian: python3-sklearn) and the kintraj package on PYTHONPATH
(only its numpy reader, kintraj/features.py, is used).
"""
import argparse
import sys

import numpy as np


def soft_histogram(centres, Z, sigma=1.0):
    """Kernel-codebook histogram (bow::soft_histogram): descriptor i gives word j the weight
    exp(-|z_i - c_j|^2 / (2 sigma^2)) normalised over j; the mean over i (sums to 1)."""
    if len(Z) == 0:
        return np.zeros(len(centres))
    D = ((Z[:, None, :] - centres[None, :, :]) ** 2).sum(axis=2)
    W = np.exp(-(D - D.min(axis=1, keepdims=True)) / (2 * sigma * sigma))
    return (W / W.sum(axis=1, keepdims=True)).mean(axis=0)


def power_l2(v, alpha=0.5):
    """sign(v) |v|^alpha, then divided by its L2 norm (the zero vector stays zero)."""
    v = np.sign(v) * np.abs(v) ** alpha
    n = np.linalg.norm(v)
    return v / n if n > 0 else v


def fisher_gradients(weights, means, variances, Z):
    """The normalised gradients of the rows of Z's mean log-likelihood under a diagonal GMM
    (Perronnin, Sanchez and Mensink 2010, eqs. 16-17): with gamma_ik the posteriors and
    e_ik = (z_i - mu_k) / sigma_k,
      u_k = sum_i gamma_ik e_ik / (n sqrt(w_k)),  v_k = sum_i gamma_ik (e_ik^2 - 1) / (n sqrt(2 w_k));
    returns (U, V), each K x d.  Z needs at least one row."""
    sd = np.sqrt(variances)
    E = (Z[:, None, :] - means[None, :, :]) / sd[None, :, :]                     # n x K x d
    logp = np.log(weights)[None, :] - 0.5 * (E ** 2).sum(axis=2) - np.log(sd).sum(axis=1)[None, :]
    G = np.exp(logp - logp.max(axis=1, keepdims=True))
    G /= G.sum(axis=1, keepdims=True)                                            # posteriors, n x K
    n = len(Z)
    U = np.einsum("nk,nkd->kd", G, E) / (n * np.sqrt(weights))[:, None]
    V = np.einsum("nk,nkd->kd", G, E ** 2 - 1) / (n * np.sqrt(2 * weights))[:, None]
    return U, V


def fisher_vector(weights, means, variances, Z, alpha=0.5):
    """The improved Fisher vector: `fisher_gradients` (U, V) flattened side by side (2 K d
    numbers), power- and L2-normalised.  No rows: the zero vector."""
    K, d = means.shape
    if len(Z) == 0:
        return np.zeros(2 * K * d)
    U, V = fisher_gradients(weights, means, variances, Z)
    return power_l2(np.concatenate([U.ravel(), V.ravel()]), alpha)


def vlad(centres, Z, alpha=0.5):
    """VLAD of the rows of Z (Jegou et al. 2010): per word, the sum of the residuals z_i - c_j
    of the descriptors nearest to it, each word's sum L2-normalised, then power and L2 over
    the whole: K d numbers.  No rows (or every descriptor on its word): the zero vector."""
    K, d = centres.shape
    V = np.zeros((K, d))
    if len(Z):
        words = ((Z[:, None, :] - centres[None, :, :]) ** 2).sum(axis=2).argmin(axis=1)
        np.add.at(V, words, Z - centres[words])
    n = np.linalg.norm(V, axis=1, keepdims=True)
    V = np.divide(V, n, out=np.zeros_like(V), where=n > 1e-12)
    return power_l2(V.ravel(), alpha)


def chi2_distance(A, B):
    """sum_i (a_i - b_i)^2 / (a_i + b_i) for every pair of rows (0 / 0 = 0)."""
    s = A[:, None, :] + B[None, :, :]
    d = (A[:, None, :] - B[None, :, :]) ** 2
    return np.divide(d, s, out=np.zeros_like(d), where=s > 0).sum(axis=2)


ENCODINGS = ("bow", "soft", "fisher", "vlad")


def encode(videos, models, encoding):
    """One row per video: the channels' encodings side by side (`models` as `evaluate` fits
    them: per channel (scaler, k-means or GMM))."""
    rows = []
    for channels in videos:
        parts = []
        for c, (scaler, m) in enumerate(models):
            x = channels[c]
            Z = scaler.transform(x) if len(x) else np.zeros((0, scaler.n_features_in_))
            if encoding == "bow":
                k = m.n_clusters
                parts.append(np.bincount(m.predict(Z), minlength=k) / len(Z) if len(Z) else np.zeros(k))
            elif encoding == "soft":
                parts.append(soft_histogram(m.cluster_centers_, Z))
            elif encoding == "fisher":
                parts.append(fisher_vector(m.weights_, m.means_, m.covariances_, Z) / np.sqrt(len(models)))
            else:
                parts.append(vlad(m.cluster_centers_, Z) / np.sqrt(len(models)))
        rows.append(np.concatenate(parts))
    return np.array(rows)


def evaluate(videos, y, groups, codebook=250, sample=20000, seed=1, c_grid=(0.1, 1, 10, 100, 1000),
             encoding="bow", components=16):
    """Leave-one-subject-out accuracy of the encoding + SVM (chi2 kernel for the histograms,
    linear for Fisher vectors and VLAD); returns (accuracy, per-subject dict, predictions in
    the order of `y`)."""
    from sklearn.cluster import KMeans, MiniBatchKMeans
    from sklearn.mixture import GaussianMixture
    from sklearn.model_selection import GridSearchCV, GroupKFold
    from sklearn.preprocessing import StandardScaler
    from sklearn.svm import SVC

    if encoding not in ENCODINGS:
        raise ValueError(f"unknown encoding '{encoding}' (expected one of {', '.join(ENCODINGS)})")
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
            Z = scaler.transform(x[pick])
            if encoding in ("bow", "soft"):
                m = MiniBatchKMeans(n_clusters=min(codebook, len(pick)), random_state=seed, n_init=3, batch_size=2048).fit(Z)
            elif encoding == "fisher":
                # reg_covar: a variance floor of 1e-3 standardised units, so a component on a
                # few identical descriptors cannot collapse.
                m = GaussianMixture(min(components, len(pick)), covariance_type="diag", reg_covar=1e-3, random_state=seed).fit(Z)
            else:
                m = KMeans(n_clusters=min(components, len(pick)), random_state=seed, n_init=3).fit(Z)
            models.append((scaler, m))
        Htr, Hte = encode([videos[i] for i in train], models, encoding), encode([videos[i] for i in test], models, encoding)
        if encoding in ("bow", "soft"):
            Dtr = chi2_distance(Htr, Htr)
            gamma = 1.0 / max(Dtr[np.triu_indices(len(Htr), 1)].mean(), 1e-12)
            Ktr, Kte = np.exp(-gamma * Dtr), np.exp(-gamma * chi2_distance(Hte, Htr))
        else:
            Ktr, Kte = Htr @ Htr.T, Hte @ Htr.T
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
    p.add_argument("--encoding", choices=ENCODINGS, default="bow",
                   help="bow: hard histograms; soft: kernel codebook (sigma 1); fisher: Fisher vectors of a GMM; "
                        "vlad (default bow)")
    p.add_argument("--codebook", type=int, default=250, help="words per channel of bow and soft (default 250: the dense preset's)")
    p.add_argument("--components", type=int, default=16, help="Gaussians (fisher) or words (vlad) per channel (default 16)")
    p.add_argument("--sample", type=int, default=20000, help="descriptors k-means is fitted on, per channel (default 20000)")
    p.add_argument("--seed", type=int, default=1, help="seed of the sample, of k-means and of the GMM (default 1)")
    a = p.parse_args(argv)
    if a.codebook < 1 or a.sample < 1 or a.components < 1:
        p.error("--codebook, --components and --sample must be positive")
    from kintraj.features import read_extracted

    videos, y, groups, failed = read_extracted(a.folder, split_channels=True)
    for video, error in failed:
        print(f"sklearn_eval: warning: {video}: left out (extraction failed: {error})", file=sys.stderr)
    if len(set(groups)) < 2 or len(set(y)) < 2:
        print("sklearn_eval: needs at least two subjects and two gestures", file=sys.stderr)
        return 2
    accuracy, per_subject, _ = evaluate(videos, y, groups, a.codebook, a.sample, a.seed,
                                        encoding=a.encoding, components=a.components)
    print(f"{len(y)} videos, {len(set(y))} gestures, {len(per_subject)} subjects, "
          f"{sum(len(x) for v in videos for x in v)} descriptors")
    for g, acc in per_subject.items():
        print(f"  subject {g}: {100 * acc:.1f}%")
    print(f"leave-one-subject-out accuracy (GroupKFold): {100 * accuracy:.1f}%")
    return 0


if __name__ == "__main__":
    sys.exit(main())
