"""Extracted descriptors (`kintraj_gesture extract`, docs/formats.md "Extracted descriptors")
as arrays for scikit-learn, PyTorch or kintraj.BowClassifier.  numpy only: no C++ needed, so
it also runs where the module was not built (copy this file)."""
import csv
import os

import numpy as np

INDEX_COLUMNS = ("video", "subject", "gesture", "bytes", "mtime_ns", "settings", "file", "tracks",
                 "descriptors", "channels", "status", "error")


def read_extracted(folder, channel=None, split_channels=False):
    """Reads an extraction folder: returns (X, y, groups, failed).

    X is a list with one (n_i, d) float64 array per video that was extracted (the descriptors
    of `channel` only when it is given, else of every channel, the channel column dropped;
    `numpy.load` of the file keeps it); with `split_channels`, one list per video of its
    channels' (n_c, d) arrays instead (as many as the index's `channels` column, in channel
    order: what kintraj.BowClassifier.fit and kintraj.extract_video use), y the gestures and groups the
    subjects (for scikit-learn's GroupKFold), failed a list of (video, error) of the videos the
    extraction could not process.  Raises FileNotFoundError when the folder has no index.csv
    (an extraction still running) and ValueError on a malformed index or descriptor file."""
    index = os.path.join(folder, "index.csv")
    if not os.path.exists(index):
        raise FileNotFoundError(f"{index}: no index: the extraction is not complete (run the missing shards)")
    X, y, groups, failed = [], [], [], []
    with open(index, newline="") as f:
        rows = csv.reader(f)
        header = next(rows, None)
        if tuple(header or ()) != INDEX_COLUMNS:
            raise ValueError(f"{index}: header must be {','.join(INDEX_COLUMNS)}")
        for line, row in enumerate(rows, start=2):
            if not row:
                continue
            if len(row) != len(INDEX_COLUMNS):
                raise ValueError(f"{index}, line {line}: expected {len(INDEX_COLUMNS)} fields, got {len(row)}")
            r = dict(zip(INDEX_COLUMNS, row))
            if r["status"] != "ok":
                failed.append((r["video"], r["error"]))
                continue
            a = np.load(os.path.join(folder, r["file"]), allow_pickle=False)
            if a.ndim != 2 or a.shape[1] < 1 or a.dtype != np.float64:
                raise ValueError(f"{r['file']}: expected a 2-D float64 array with the channel in column 0")
            if split_channels:
                X.append([a[a[:, 0] == c, 1:] for c in range(int(r["channels"]))])
            else:
                X.append(a[:, 1:] if channel is None else a[a[:, 0] == channel, 1:])
            y.append(r["gesture"])
            groups.append(r["subject"])
    return X, y, groups, failed
