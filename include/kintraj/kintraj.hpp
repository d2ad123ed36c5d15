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
#include "kintraj/io/csv.hpp"
#include "kintraj/io/flow_io.hpp"
#include "kintraj/io/frame_io.hpp"
#include "kintraj/io/manifest.hpp"
#include "kintraj/io/trajectory_io.hpp"
#include "kintraj/opencv/convert.hpp"
#include "kintraj/synth/body.hpp"
#include "kintraj/synth/dataset.hpp"
#include "kintraj/synth/gesture.hpp"
#include "kintraj/synth/noise.hpp"
#include "kintraj/synth/random.hpp"
#include "kintraj/synth/render.hpp"
#include "kintraj/synth/variation.hpp"
#include "kintraj/synth/video.hpp"
#include "kintraj/track/trajectory.hpp"

#endif  // KINTRAJ_KINTRAJ_HPP
