#ifndef KINTRAJ_IO_TRAJECTORY_IO_HPP
#define KINTRAJ_IO_TRAJECTORY_IO_HPP

/// \file
/// Trajectory files: CSV with header `track_id,frame,x,y,z,u,v`, one row per
/// tracked point; x, y, z metres in the camera frame, u, v pixels (empty when
/// unknown, e.g. skeleton joints).  Rows of a track have consecutive frames.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "kintraj/core/error.hpp"
#include "kintraj/core/trajectory.hpp"
#include "kintraj/io/atomic_file.hpp"
#include "kintraj/io/csv.hpp"

namespace kintraj::io {

inline constexpr const char* trajectory_csv_header = "track_id,frame,x,y,z,u,v";

/// Writes trajectories as CSV through `output_file` (atomically; `-` is standard output).  Positions with 9 significant digits
/// (sub-micrometre), pixels with 7.
inline void write_trajectories(const std::filesystem::path& path, const std::vector<trajectory>& tracks) {
  std::string text = std::string(trajectory_csv_header) + "\n";
  char line[160];
  for (const auto& t : tracks) {
    if (!t.pixels.empty() && t.pixels.size() != t.points.size())
      throw invalid_argument("write_trajectories: track " + std::to_string(t.id) + " has " +
                             std::to_string(t.points.size()) + " points but " + std::to_string(t.pixels.size()) + " pixels");
    for (std::size_t i = 0; i < t.points.size(); ++i) {
      const auto& p = t.points[i];
      int n = std::snprintf(line, sizeof line, "%lld,%d,%.9g,%.9g,%.9g", static_cast<long long>(t.id),
                            t.start_frame + static_cast<int>(i), p.x(), p.y(), p.z());
      text.append(line, static_cast<std::size_t>(n));
      if (t.pixels.empty()) n = std::snprintf(line, sizeof line, ",,\n");
      else n = std::snprintf(line, sizeof line, ",%.7g,%.7g\n", static_cast<double>(t.pixels[i].x()), static_cast<double>(t.pixels[i].y()));
      text.append(line, static_cast<std::size_t>(n));
    }
  }
  write_file(path, text);
}

/// Reads a trajectory CSV.  Tracks come out sorted by id; rows of one track may be
/// in any order but must cover consecutive frames with no repeat.  Throws
/// `file_error` naming the file (and the line) on: missing file, wrong header,
/// wrong field count, non-numbers, NaN/Inf positions, z <= 0, a gap or a repeated
/// frame within a track, u/v given on some rows of a track but not others.
inline std::vector<trajectory> read_trajectories(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw file_error(path, std::filesystem::exists(path) ? "cannot open" : "file not found");
  std::string line;
  if (!std::getline(in, line)) throw file_error(path, "empty file (expected header '" + std::string(trajectory_csv_header) + "')");
  if (csv::trim(line) != trajectory_csv_header)
    throw file_error(path, 1, "header must be '" + std::string(trajectory_csv_header) + "', got '" + std::string(csv::trim(line)) + "'");
  struct row {
    int frame;
    Eigen::Vector3d p;
    Eigen::Vector2f uv;
    bool has_uv;
    long line;
  };
  std::map<long long, std::vector<row>> by_id;
  long n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (csv::trim(line).empty()) continue;
    const auto f = csv::split(line);
    if (f.size() != 7) throw file_error(path, n, "expected 7 fields, got " + std::to_string(f.size()));
    row r;
    const long long id = csv::to_int(f[0], path, n, "track_id");
    const long long frame = csv::to_int(f[1], path, n, "frame");
    if (frame < 0 || frame > 100000000) throw file_error(path, n, "column 'frame': out of range");
    r.frame = static_cast<int>(frame);
    r.p = {csv::to_double(f[2], path, n, "x"), csv::to_double(f[3], path, n, "y"), csv::to_double(f[4], path, n, "z")};
    if (!(r.p.z() > 0)) throw file_error(path, n, "column 'z': depth must be > 0 metres");
    r.has_uv = !(f[5].empty() && f[6].empty());
    if (r.has_uv) {
      const double u = csv::to_double(f[5], path, n, "u"), v = csv::to_double(f[6], path, n, "v");
      if (!(std::abs(u) <= std::numeric_limits<float>::max() && std::abs(v) <= std::numeric_limits<float>::max()))
        throw file_error(path, n, "columns 'u', 'v': pixel coordinate beyond the float range");
      r.uv = {static_cast<float>(u), static_cast<float>(v)};
    }
    r.line = n;
    by_id[id].push_back(r);
  }
  std::vector<trajectory> out;
  out.reserve(by_id.size());
  for (auto& [id, rows] : by_id) {
    std::sort(rows.begin(), rows.end(), [](const row& a, const row& b) { return a.frame < b.frame; });
    trajectory t;
    t.id = id;
    t.start_frame = rows.front().frame;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (rows[i].frame != t.start_frame + static_cast<int>(i))
        throw file_error(path, rows[i].line,
                         "track " + std::to_string(id) + ": frame " + std::to_string(rows[i].frame) +
                             (i > 0 && rows[i].frame == rows[i - 1].frame ? " repeated" : " leaves a gap"));
      if (rows[i].has_uv != rows.front().has_uv)
        throw file_error(path, rows[i].line, "track " + std::to_string(id) + ": u, v given on some rows only");
      t.points.push_back(rows[i].p);
      if (rows[i].has_uv) t.pixels.push_back(rows[i].uv);
    }
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace kintraj::io

#endif  // KINTRAJ_IO_TRAJECTORY_IO_HPP
