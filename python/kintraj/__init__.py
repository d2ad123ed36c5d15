"""kintraj: RGB-D motion analysis (scene flow, dense 3-D trajectories, kinematic descriptors,
bag-of-kinematic-words gesture classifier) from Python, over the header-only C++ library.

Arrays are numpy: images (H, W) float32 views of a Frame's memory, scene flow (H, W, 3) float32
metres per frame, trajectory points (N, 3) float64 metres and pixels (N, 2) float32 (views),
descriptors (n, 8) float64.  Errors: ValueError (bad argument), kintraj.FileError (an OSError
naming the file), RuntimeError (anything else), each with the library's message.  Long calls
(reading, scene flow, tracking, descriptors, fit, predict) release the GIL, so threads run
them in parallel.

    import kintraj, numpy as np
    cam = kintraj.read_camera("teddy/camera.yaml")
    t = kintraj.read_frame("teddy/rgb1.png", "teddy/depth1.png", cam)
    t1 = kintraj.read_frame("teddy/rgb2.png", "teddy/depth2.png", cam)
    v = kintraj.scene_flow(t, t1, preset="balanced")
"""

from ._kintraj import (  # noqa: F401  (the public API)
    DESCRIPTOR_COLUMNS,
    BowClassifier,
    Camera,
    FileError,
    Frame,
    KinematicParams,
    Sequence,
    Trajectory,
    descriptors,
    extract_video,
    extraction_settings,
    mirror_parity,
    pyramid_descriptors,
    shape_descriptors,
    read_camera,
    read_frame,
    read_image,
    run_opencv_on_openmp,
    scene_flow,
    track,
    write_camera,
)

from .features import read_extracted  # noqa: E402,F401  (numpy only)

__version__ = "0.1.0"

for _cls in (BowClassifier, Camera, FileError, Frame, KinematicParams, Sequence, Trajectory):
    _cls.__module__ = __name__  # kintraj.Frame, not kintraj._kintraj.Frame, in reprs and errors
del _cls

#: Scene-flow presets, cheapest first (docs/scene_flow.md).
FLOW_PRESETS = ("fast", "realtime", "balanced", "accurate")


def read_sequence(folder, camera=None, sensor=None, fps=None):
    """Opens an RGB-D sequence folder (rgb/ + depth/ folders, or the TUM layout): a
    Sequence of len(seq) frames, seq[i] read from disk on demand.  The camera is `camera`,
    else the nearest camera.yaml in the folder or above it, else the named `sensor`
    ("kinect-v1", "tum", "kinect-v2") scaled to the frame size, else TUM's defaults for the
    TUM layout; anything else raises FileError (the depth units would be a guess).  The
    frame rate is `fps`, else camera.yaml's, the TUM timestamps' or the sensor's."""
    return Sequence(folder, camera=camera, sensor=sensor, fps=fps)


__all__ = [
    "DESCRIPTOR_COLUMNS", "FLOW_PRESETS", "BowClassifier", "Camera", "FileError", "Frame",
    "KinematicParams", "Sequence", "Trajectory", "descriptors", "extract_video", "extraction_settings", "mirror_parity",
    "pyramid_descriptors", "shape_descriptors",
    "read_camera", "read_extracted", "read_frame", "read_image", "read_sequence", "run_opencv_on_openmp", "scene_flow", "track",
    "write_camera",
]
