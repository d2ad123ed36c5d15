"""kintraj.read_extracted: the extraction folder's documented format (docs/formats.md)."""
import numpy as np
import pytest

import kintraj
from kintraj.features import INDEX_COLUMNS


def write_folder(folder, videos):
    """An extraction folder as kintraj_gesture extract writes it: per video an (n, 1 + d)
    float64 .npy (column 0 the channel) and a row of index.csv."""
    lines = [",".join(INDEX_COLUMNS)]
    for name, subject, gesture, a in videos:
        if a is None:
            lines.append(f"{name},{subject},{gesture},10,5,abc,,0,0,0,failed,{name}: cannot decode; truncated")
            continue
        stem = name.replace("/", "_") + "-00000000"
        np.save(folder / f"{stem}.npy", a)
        lines.append(f"{name},{subject},{gesture},10,5,abc,{stem}.npy,{len(a)},{len(a)},2,ok,")
    (folder / "index.csv").write_text("\n".join(lines) + "\n")


def test_read_extracted_gives_arrays_labels_groups_and_failures(tmp_path):
    rng = np.random.default_rng(3)
    a = np.column_stack([np.array([0, 0, 1.0]), rng.normal(size=(3, 8))])
    b = np.column_stack([np.array([1, 1.0]), rng.normal(size=(2, 8))])
    write_folder(tmp_path, [("v/a", "s1", "ring", a), ("v/bad", "s1", "push", None), ("v/b", "s2", "push", b)])
    X, y, groups, failed = kintraj.read_extracted(tmp_path)
    assert y == ["ring", "push"] and groups == ["s1", "s2"]
    assert failed == [("v/bad", "v/bad: cannot decode; truncated")]
    np.testing.assert_array_equal(X[0], a[:, 1:])
    np.testing.assert_array_equal(X[1], b[:, 1:])
    X0, _, _, _ = kintraj.read_extracted(tmp_path, channel=0)
    assert [x.shape for x in X0] == [(2, 8), (0, 8)]


def test_read_extracted_names_an_incomplete_or_malformed_folder(tmp_path):
    with pytest.raises(FileNotFoundError, match="not complete"):
        kintraj.read_extracted(tmp_path)
    (tmp_path / "index.csv").write_text("video,subject\n")
    with pytest.raises(ValueError, match="header"):
        kintraj.read_extracted(tmp_path)
    (tmp_path / "index.csv").write_text(",".join(INDEX_COLUMNS) + "\nv,s,g,1,2\n")
    with pytest.raises(ValueError, match="line 2: expected 12 fields"):
        kintraj.read_extracted(tmp_path)
