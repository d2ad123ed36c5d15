#ifndef KINTRAJ_KINTRAJ_HPP
#define KINTRAJ_KINTRAJ_HPP

/// \file
/// The umbrella header: every public kintraj header except kintraj/testing/ and
/// the optional OpenNI2 adapter.

#include "kintraj/bow/concepts.hpp"
#include "kintraj/bow/encoding.hpp"
#include "kintraj/bow/kmeans.hpp"
#include "kintraj/bow/standardiser.hpp"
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
#include "kintraj/kinematics/concepts.hpp"
#include "kintraj/kinematics/curvature.hpp"
#include "kintraj/kinematics/descriptor.hpp"
#include "kintraj/kinematics/path.hpp"
#include "kintraj/kinematics/speed.hpp"
#include "kintraj/kinematics/statistics.hpp"
#include "kintraj/kinematics/torsion.hpp"
#include "kintraj/kinematics/velocity_angle.hpp"
#include "kintraj/learn/bow_classifier.hpp"
#include "kintraj/learn/descriptor_cache.hpp"
#include "kintraj/learn/evaluate.hpp"
#include "kintraj/learn/protocol.hpp"
#include "kintraj/learn/report.hpp"
#include "kintraj/learn/svm.hpp"
#include "kintraj/learn/video_source.hpp"
#include "kintraj/opencv/convert.hpp"
#include "kintraj/track/trajectory.hpp"

#endif  // KINTRAJ_KINTRAJ_HPP
