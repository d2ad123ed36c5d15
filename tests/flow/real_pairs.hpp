#ifndef KINTRAJ_TESTS_FLOW_REAL_PAIRS_HPP
#define KINTRAJ_TESTS_FLOW_REAL_PAIRS_HPP

// The scored frame pairs of the accuracy tests (docs/scene_flow.md): Middlebury Teddy, the
// real TUM fr2/desk pair against its rigid reference (with opencv_rgbd), and rendered gesture
// pairs with exact truth.  Each pair carries what flow::score_scene_flow needs.

#include <cstdint>
#include <optional>
#include <vector>

#include <opencv2/video/tracking.hpp>

#include "kintraj/core/scene_flow_field.hpp"
#include "kintraj/flow/flow_metrics.hpp"
#include "kintraj/flow/lift_optical_flow.hpp"
#include "kintraj/flow/rigid_flow.hpp"
#include "kintraj/io/camera_io.hpp"
#include "kintraj/io/flow_io.hpp"
#include "kintraj/io/frame_io.hpp"
#include "kintraj/opencv/convert.hpp"
#include "kintraj/synth/video.hpp"
#include "test_support.hpp"
#if defined(KINTRAJ_HAVE_RGBD)
#include "kintraj/flow/rgbd_odometry.hpp"
#endif

namespace kintraj::test_pairs {

struct scored_pair {
  rgbd_frame a, b;
  scene_flow_field gt;
  optical_flow_field gt_of;
  image<std::uint8_t> mask;
  flow::scene_flow_metrics score(const scene_flow_field& v) const {
    return flow::score_scene_flow(v, gt, gt_of, mask, a.depth_m, a.camera);
  }
};

/// DIS (medium preset) optical flow lifted to 3-D through the depth maps: the peer to beat.
inline scene_flow_field dis_medium_lifted(const rgbd_frame& a, const rgbd_frame& b) {
  cv::Mat of;
  cv::DISOpticalFlow::create(cv::DISOpticalFlow::PRESET_MEDIUM)->calc(intensity_to_mat8(a.intensity), intensity_to_mat8(b.intensity), of);
  return flow::lift_optical_flow(optical_flow_from_mat(of), a, b);
}

#if defined(KINTRAJ_HAVE_RGBD)
/// The TUM fr2/desk pair scored against the rigid flow of OpenCV's RGB-D odometry, on the
/// pixels both frames see (flow::rigid_reference_mask, 5 cm), or nullopt without the data.
inline std::optional<scored_pair> tum() {
  const auto dir = testing_support::data_path("tum-fr2-desk-pair");
  if (!dir) return std::nullopt;
  scored_pair p;
  const auto cam = io::read_camera(*dir / "camera.yaml");
  p.a = io::read_rgbd_frame(*dir / "rgb1.png", *dir / "depth1.png", cam);
  p.b = io::read_rgbd_frame(*dir / "rgb2.png", *dir / "depth2.png", cam);
  const auto T = flow::estimate_rigid_motion(p.a, p.b);
  p.gt = flow::rigid_scene_flow(p.a.depth_m, cam, T);
  p.gt_of = to_optical_flow(p.gt, p.a.depth_m, cam);
  p.mask = flow::rigid_reference_mask(p.a.depth_m, cam, T, &p.b.depth_m, 0.05);
  return p;
}
#endif

/// Three rendered gestures (ring, rotation, flexion), 320x240 with Kinect v1 noise, the pair in
/// the middle of each video, scored wherever the truth is defined.
inline std::vector<scored_pair> rendered_gestures() {
  std::vector<scored_pair> out;
  for (const auto g : {synth::gesture::ring, synth::gesture::rotation, synth::gesture::flexion}) {
    synth::sequence_spec spec;
    spec.motion.kind = g;
    const synth::video v(spec);
    const int i = v.size() / 2;
    synth::render_buffers clean;
    scored_pair p;
    p.a = v.frame(i, clean);
    p.b = v.frame(i + 1);
    p.gt = v.scene_flow(i, clean, p.a);
    p.gt_of = to_optical_flow(p.gt, p.a.depth_m, v.camera());
    p.mask = image<std::uint8_t>(p.a.width(), p.a.height(), std::uint8_t{0});
    for (int y = 0; y < p.a.height(); ++y)
      for (int x = 0; x < p.a.width(); ++x) p.mask(x, y) = p.gt.valid(x, y) ? 255 : 0;
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace kintraj::test_pairs

#endif
