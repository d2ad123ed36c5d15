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
#include "kintraj/track/trajectory.hpp"

#endif  // KINTRAJ_KINTRAJ_HPP
