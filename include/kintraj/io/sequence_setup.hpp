#ifndef KINTRAJ_IO_SEQUENCE_SETUP_HPP
#define KINTRAJ_IO_SEQUENCE_SETUP_HPP

/// \file
/// The camera setups of many sequence folders (a dataset manifest's), found before any frame
/// is decoded: which frame sizes, intrinsics, depth scales and frame rates are in use and
/// where each came from, one entry per distinct setup, so a program prints one line for a
/// dataset recorded with one camera rather than one per video; and a folder whose camera
/// cannot be set up (no camera.yaml and no camera or sensor given) is an error naming it
/// before any work.  docs/formats.md, "Camera and frame rate".

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "kintraj/core/camera.hpp"
#include "kintraj/core/error.hpp"
#include "kintraj/io/sequence.hpp"

namespace kintraj::io {

/// One camera setup shared by sequence folders: their frame size, camera and frame rate, and
/// where these came from (as `rgbd_sequence::camera_source` and `fps_source` say).
struct sequence_setup {
  int width = 0, height = 0;           ///< frame size, pixels
  pinhole_camera<double> camera;       ///< intrinsics (pixels) and depth_scale (units per metre)
  double fps = 30;                     ///< frames per second
  /// "given", "sensor <name>", "TUM defaults", "camera.yaml <path>" when the folders share one
  /// camera file ("camera.yaml <path> (given)" when it is `sequence_options::camera_file`), or
  /// "camera.yaml (N files)" when each has its own with the same contents.
  std::string camera_source;
  std::string fps_source;  ///< "given", "camera.yaml", "timestamps", "sensor fps given", "sensor <name>", "assumed..."
  std::vector<std::filesystem::path> folders;  ///< the folders with this setup, in input order

  /// One line: "N sequences of WxH; camera fx .. fy .. cx .. cy .., depth S units/m (source);
  /// F fps (source)".
  std::string describe() const {
    char b[400];
    std::snprintf(b, sizeof b, "%zu sequence%s of %dx%d; camera fx %.6g fy %.6g cx %.6g cy %.6g, depth %.6g units/m (%s); %.6g fps (%s)",
                  folders.size(), folders.size() == 1 ? "" : "s", width, height, camera.fx, camera.fy, camera.cx, camera.cy,
                  camera.depth_scale, camera_source.c_str(), fps, fps_source.c_str());
    return b;
  }
};

/// What `survey_sequences` found.
struct sequence_survey {
  std::vector<sequence_setup> setups;  ///< distinct setups, in the order of their first folder
  /// Folders that could not be opened for another reason than their camera (missing frames,
  /// an unreadable image, ...) with the error: one bad video, left for the caller to report
  /// when it processes that video.
  std::vector<std::pair<std::filesystem::path, std::string>> unopened;
};

/// Opens every folder as an `rgbd_sequence` with `options` (lists the frames, reads the first
/// image's header and the camera file, decodes no frame) and groups them by setup: equal
/// frame size, intrinsics, depth scale and frame rate with the same kind of source are one
/// setup (folders with their own camera.yaml of the same contents included).  Throws the
/// `camera_setup_error` of the first folder whose camera cannot be set up (it names the
/// folder; a sensor of another aspect ratio than its frames, and bad options such as an
/// unknown sensor, are one too); other `file_error`s are collected in `unopened`.
inline sequence_survey survey_sequences(const std::vector<std::filesystem::path>& folders, const sequence_options& options = {}) {
  sequence_survey out;
  // Per setup: the camera files its folders use (one shared file is named, several counted).
  std::vector<std::vector<std::filesystem::path>> files;
  for (const auto& folder : folders) {
    std::optional<rgbd_sequence> seq;
    try {
      seq.emplace(folder, options);
    } catch (const camera_setup_error&) {
      throw;
    } catch (const invalid_argument& e) {
      // Bad options (an unknown sensor, a non-positive fps or sensor fps): a setting, named with the folder.
      throw camera_setup_error(folder, e.what());
    } catch (const file_error& e) {
      out.unopened.emplace_back(folder, e.what());
      continue;
    }
    sequence_setup s;
    std::tie(s.width, s.height) = seq->frame_size();
    s.camera = seq->camera();
    s.fps = seq->fps();
    s.camera_source = seq->camera_file() ? std::string("camera.yaml") : seq->camera_source();
    s.fps_source = seq->fps_source();
    const auto same = [&](const sequence_setup& t) {
      const auto& a = s.camera;
      const auto& c = t.camera;
      return std::tie(s.width, s.height, a.fx, a.fy, a.cx, a.cy, a.depth_scale, s.fps, s.camera_source, s.fps_source) ==
             std::tie(t.width, t.height, c.fx, c.fy, c.cx, c.cy, c.depth_scale, t.fps, t.camera_source, t.fps_source);
    };
    std::size_t k = 0;
    while (k < out.setups.size() && !same(out.setups[k])) ++k;
    if (k == out.setups.size()) {
      out.setups.push_back(std::move(s));
      files.emplace_back();
    }
    out.setups[k].folders.push_back(folder);
    if (const auto& f = seq->camera_file()) {
      auto& fk = files[k];
      if (std::find(fk.begin(), fk.end(), *f) == fk.end()) fk.push_back(*f);
    }
  }
  for (std::size_t k = 0; k < out.setups.size(); ++k) {
    if (files[k].size() == 1)
      out.setups[k].camera_source = "camera.yaml " + files[k].front().string() + (options.camera_file ? " (given)" : "");
    else if (files[k].size() > 1) out.setups[k].camera_source = "camera.yaml (" + std::to_string(files[k].size()) + " files)";
  }
  return out;
}

}  // namespace kintraj::io

#endif  // KINTRAJ_IO_SEQUENCE_SETUP_HPP
