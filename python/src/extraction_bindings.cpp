/// \file
/// The `kintraj._kintraj` extension, third unit: one video's extraction
/// (pipeline/video_descriptors.hpp), the unit of work of `kintraj_gesture extract`.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "kintraj/core/error.hpp"
#include "kintraj/flow/motion_region.hpp"
#include "kintraj/pipeline/video_descriptors.hpp"
#include "kintraj/pipeline/video_tracker.hpp"

namespace kintraj::python {
namespace {

using namespace pybind11::literals;

/// The settings of one extraction, as `kintraj_gesture extract`'s options give them.
struct extraction_args {
  pipeline::video_descriptor_params descriptors;
  pipeline::video_tracking_params tracking;
};

/// The options of `kintraj_gesture extract` onto the library's settings, in the program's
/// order: the feature preset first, then the options given (None: the preset's value).
extraction_args make_args(const std::string& feature_preset, double fps, const std::optional<std::string>& features,
                          std::optional<double> depth_sigma_frames, std::optional<int> window, std::optional<int> stride,
                          const std::optional<std::string>& channels, bool normalise, const std::string& flow_preset,
                          bool static_camera, const std::string& static_test) {
  extraction_args a;
  a.descriptors = pipeline::video_descriptor_params::preset(feature_preset);
  a.descriptors.kin.fps = fps;
  if (features) a.descriptors.features = *features;
  if (depth_sigma_frames) a.descriptors.depth_sigma_frames = *depth_sigma_frames;
  if (window) a.descriptors.window = *window;
  if (stride) a.descriptors.stride = *stride;
  if (channels) a.descriptors.channels = *channels;
  a.descriptors.normalise = normalise;
  a.descriptors.validate();
  a.tracking.flow_preset = flow::preset_from_string(flow_preset);
  if (static_camera) {
    a.tracking.static_camera = flow::motion_region_params{};
    a.tracking.static_camera->noise = std::nullopt;
  } else {
    a.tracking.static_camera.reset();
  }
  if (static_test != "noise" && static_test != "spread")
    throw invalid_argument("static_test: expected 'noise' or 'spread', got '" + static_test + "'");
  a.tracking.noise_aware =
      static_test == "noise" ? std::optional<track::noise_static_test>(track::noise_static_test{}) : std::nullopt;
  a.tracking.validate();
  return a;
}

/// settings.txt's text for `video`'s kind of provider: one key=value per line.
std::string settings_text(const std::filesystem::path& video, const extraction_args& a) {
  const auto provider = pipeline::video_provider(video, a.tracking, a.descriptors.kin.fps);
  const std::string s = pipeline::extraction_settings(a.descriptors, provider, a.tracking);
  std::string text;
  for (std::size_t i = 0; i <= s.size();) {
    const std::size_t bar = std::min(s.find('|', i), s.size());
    if (bar > i) text += s.substr(i, bar - i) + "\n";
    i = bar + 1;
  }
  return text;
}

const char* const settings_doc =
    "feature_preset: 'dense' (kin + tshape on depth-smoothed whole tracks), 'paper' (the 8 kinematic scalars) or "
    "'skeleton'; fps: the frame rate the descriptors assume (a sequence recorded at another rate is refused); "
    "features, depth_sigma_frames, window, stride, channels: override the preset (None: the preset's); normalise: "
    "kin per-video scale and tempo; flow_preset, static_camera, static_test ('noise' or 'spread'): the tracker of "
    "sequence folders.  The defaults are kintraj_gesture extract's.";

}  // namespace

void bind_extraction(py::module_& m) {
  const pipeline::video_tracking_params tracking_default{};
  const std::string preset_default = flow::to_string(tracking_default.flow_preset);
  // Both calls take the same settings keywords, with extract's defaults.
  const auto def_with_settings = [&](const char* name, auto fn, const std::string& doc) {
    m.def(name, fn, "video"_a, py::kw_only(), "feature_preset"_a = "dense", "fps"_a = 30.0, "features"_a = py::none(),
          "depth_sigma_frames"_a = py::none(), "window"_a = py::none(), "stride"_a = py::none(), "channels"_a = py::none(),
          "normalise"_a = false, "flow_preset"_a = preset_default,
          "static_camera"_a = tracking_default.static_camera.has_value(), "static_test"_a = "noise", (doc + settings_doc).c_str());
  };
  def_with_settings(
      "extract_video",
      [](const std::filesystem::path& video, const std::string& feature_preset, double fps, const std::optional<std::string>& features,
         std::optional<double> depth_sigma_frames, std::optional<int> window, std::optional<int> stride,
         const std::optional<std::string>& channels, bool normalise, const std::string& flow_preset, bool static_camera,
         const std::string& static_test) {
        const extraction_args a = make_args(feature_preset, fps, features, depth_sigma_frames, window, stride, channels, normalise,
                                            flow_preset, static_camera, static_test);
        learn::video_features v;
        {
          py::gil_scoped_release nogil;
          v = pipeline::extract_video(video, a.descriptors, a.tracking);
        }
        py::list out;
        for (const auto& c : v.channels) out.append(to_array(c));
        return out;
      },
      "One video's descriptors, as kintraj_gesture extract computes them: a list with one (n_c, d) float64 "
      "array per channel (d = 23 for the dense preset: the 8 kinematic scalars, then the 15 of tshape).  "
      "`video` is an RGB-D sequence folder (kintraj_synth renders them; scene flow + the dense tracker) or a "
      "tracks CSV file.  Runs without the GIL.  A missing or unreadable video raises kintraj.FileError "
      "naming it; bad settings ValueError.  ");
  def_with_settings(
      "extraction_settings",
      [](const std::filesystem::path& video, const std::string& feature_preset, double fps, const std::optional<std::string>& features,
         std::optional<double> depth_sigma_frames, std::optional<int> window, std::optional<int> stride,
         const std::optional<std::string>& channels, bool normalise, const std::string& flow_preset, bool static_camera,
         const std::string& static_test) {
        return settings_text(video, make_args(feature_preset, fps, features, depth_sigma_frames, window, stride, channels, normalise,
                                              flow_preset, static_camera, static_test));
      },
      "The settings.txt text (one key=value per line) that kintraj_gesture extract writes for `video`'s kind "
      "(sequence folder or tracks file) with these settings: equal to an extraction folder's settings.txt "
      "when extract_video(video, same settings) gives that folder's numbers.  ");
}

}  // namespace kintraj::python
