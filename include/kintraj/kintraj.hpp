#ifndef KINTRAJ_KINTRAJ_HPP
#define KINTRAJ_KINTRAJ_HPP

/// \file
/// The umbrella header: every public kintraj header except kintraj/testing/ and
/// the optional OpenNI2 adapter.

#include "kintraj/core/camera.hpp"
#include "kintraj/core/error.hpp"
#include "kintraj/core/image.hpp"
#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/flow/scene_flow_field.hpp"
#include "kintraj/io/atomic_file.hpp"
#include "kintraj/io/camera_io.hpp"
#include "kintraj/io/concepts.hpp"
#include "kintraj/io/csv.hpp"
#include "kintraj/io/device_buffers.hpp"
#include "kintraj/io/flow_io.hpp"
#include "kintraj/io/frame_io.hpp"
#include "kintraj/io/manifest.hpp"
#include "kintraj/io/sequence.hpp"
#include "kintraj/io/trajectory_io.hpp"
#include "kintraj/io/vector_frame_source.hpp"
#include "kintraj/opencv/convert.hpp"
#include "kintraj/opencv/track_drawing.hpp"
#include "kintraj/track/cell_grid.hpp"
#include "kintraj/track/concepts.hpp"
#include "kintraj/track/dense_tracker.hpp"
#include "kintraj/track/grid_sampling.hpp"
#include "kintraj/track/median_flow_motion.hpp"
#include "kintraj/track/surface_depth.hpp"
#include "kintraj/track/track_step.hpp"
#include "kintraj/track/trajectory.hpp"
#include "kintraj/track/trajectory_pruning.hpp"

#endif  // KINTRAJ_KINTRAJ_HPP
