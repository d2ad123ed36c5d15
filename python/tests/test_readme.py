"""The README's Python quickstart, run exactly as it is written there."""

import os
import re
import subprocess
import sys

import numpy as np

from conftest import SOURCE_DIR, data_dir, data_path


def readme_snippet():
    text = (SOURCE_DIR / "README.md").read_text()
    section = text[text.index("\n## Python\n"):]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


def test_readme_quickstart_prints_the_teddy_mean_motion():
    data_path("middlebury-teddy")
    code = readme_snippet()
    assert len(code.strip().splitlines()) <= 7 and "kintraj.scene_flow" in code
    env = dict(os.environ, KINTRAJ_DATA_DIR=str(data_dir()))
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    m = re.fullmatch(r"mean motion \(m/frame\): \[(.*)\]\n", out.stdout, re.S)
    assert m, out.stdout
    mean = np.array(m.group(1).split(), float)
    assert mean.shape == (3,)
    assert abs(mean[0] + 0.10) < 0.005 and np.all(np.abs(mean[1:]) < 0.003)
