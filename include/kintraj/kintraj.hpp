#ifndef KINTRAJ_KINTRAJ_HPP
#define KINTRAJ_KINTRAJ_HPP

/// \file
/// The umbrella header: every public kintraj header except kintraj/testing/ and
/// the optional OpenNI2 adapter.

#include "kintraj/core/camera.hpp"
#include "kintraj/core/error.hpp"
#include "kintraj/core/image.hpp"
#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/flow/brightness_constancy.hpp"
#include "kintraj/flow/charbonnier.hpp"
#include "kintraj/flow/concepts.hpp"
#include "kintraj/flow/depth_constancy.hpp"
#include "kintraj/flow/edge_aware_smoothness.hpp"
#include "kintraj/flow/estimate_scene_flow.hpp"
#include "kintraj/flow/flow_metrics.hpp"
#include "kintraj/flow/geman_mcclure.hpp"
#include "kintraj/flow/huber.hpp"
#include "kintraj/flow/l2.hpp"
#include "kintraj/flow/lift_optical_flow.hpp"
#include "kintraj/flow/linearisation.hpp"
#include "kintraj/flow/lorentzian.hpp"
#include "kintraj/flow/pyramid.hpp"
#include "kintraj/flow/scene_flow_energy.hpp"
#include "kintraj/flow/scene_flow_field.hpp"
#include "kintraj/flow/scene_flow_solver.hpp"
#include "kintraj/flow/sift_matching.hpp"
#include "kintraj/flow/solver_parameters.hpp"
#include "kintraj/flow/sparse_matching.hpp"
#include "kintraj/io/atomic_file.hpp"
#include "kintraj/io/camera_io.hpp"
#include "kintraj/io/concepts.hpp"
#include "kintraj/io/csv.hpp"
#include "kintraj/io/device_buffers.hpp"
#include "kintraj/io/flow_io.hpp"
#include "kintraj/io/frame_io.hpp"
#include "kintraj/io/manifest.hpp"
#include "kintraj/io/msrc12.hpp"
#include "kintraj/io/sequence.hpp"
#include "kintraj/io/trajectory_io.hpp"
#include "kintraj/io/vector_frame_source.hpp"
#include "kintraj/opencv/convert.hpp"
#include "kintraj/opencv/flow_colour.hpp"
#include "kintraj/track/trajectory.hpp"

#endif  // KINTRAJ_KINTRAJ_HPP
