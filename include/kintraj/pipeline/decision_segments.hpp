#ifndef KINTRAJ_PIPELINE_DECISION_SEGMENTS_HPP
#define KINTRAJ_PIPELINE_DECISION_SEGMENTS_HPP

/// \file
/// Online decisions -> labelled segments of the frame axis, and their agreement with
/// the segments actually played (majority label per played segment, boundary errors).

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <map>
#include <vector>

#include "kintraj/core/error.hpp"
#include "kintraj/pipeline/online_recognizer.hpp"

namespace kintraj::pipeline {

/// Frames [first_frame, last_frame] carry `label` (>= 0).
struct labelled_segment {
  int label = -1;
  int first_frame = 0;
  int last_frame = 0;
};

/// The decisions with each gesture label replaced by the most frequent gesture label among
/// the decisions within `radius` of it (a mode filter over 2 radius + 1 decisions; ties and
/// "no gesture" decisions keep their own), which removes isolated flips inside a gesture.
inline std::vector<online_decision> smooth_decisions(const std::vector<online_decision>& decisions, int radius) {
  if (radius < 0) throw invalid_argument("smooth_decisions: radius must be >= 0");
  std::vector<online_decision> out = decisions;
  const int n = static_cast<int>(decisions.size());
  for (int i = 0; i < n; ++i) {
    if (decisions[static_cast<std::size_t>(i)].label < 0) continue;
    std::map<int, int> votes;
    for (int j = std::max(0, i - radius); j <= std::min(n - 1, i + radius); ++j)
      if (const int l = decisions[static_cast<std::size_t>(j)].label; l >= 0) ++votes[l];
    const int own = decisions[static_cast<std::size_t>(i)].label;
    int best = own, most = votes[own];
    for (const auto& [l, v] : votes)
      if (v > most) best = l, most = v;
    out[static_cast<std::size_t>(i)].label = best;
  }
  return out;
}

/// The segments the decisions describe.  A decision speaks for the centre of its window,
/// c = round((first_frame + frame) / 2), and labels the N frames [c - N/2, c - N/2 + N - 1]
/// (N = `every_frames`, the spacing of decisions), so the segments are aligned with the
/// motion rather than delayed by half a window.  Runs of consecutive decisions with one
/// label merge; "no gesture" decisions make no segment.  Apply `smooth_decisions` first to
/// remove isolated flips.
inline std::vector<labelled_segment> decision_segments(const std::vector<online_decision>& decisions, int every_frames) {
  if (every_frames < 1) throw invalid_argument("decision_segments: every_frames must be >= 1");
  std::vector<labelled_segment> out;
  bool open = false;
  for (const auto& d : decisions) {
    if (d.label < 0) {
      open = false;
      continue;
    }
    const int c = (d.first_frame + d.frame + 1) / 2;
    const int a = std::max(0, c - every_frames / 2), b = c - every_frames / 2 + every_frames - 1;
    if (open && out.back().label == d.label) {
      out.back().last_frame = b;
    } else {
      out.push_back({d.label, a, b});
      open = true;
    }
  }
  return out;
}

/// How one played segment was recognised.
struct segment_match {
  labelled_segment played;
  int majority = -1;       ///< the label covering most of its frames (-1: none covered)
  int start_error = -1;    ///< |first frames| of the best-overlapping predicted segment of its label (-1: none)
  int end_error = -1;      ///< |last frames| of that segment
  bool correct() const noexcept { return majority == played.label; }
  bool within(int tolerance_frames) const noexcept {
    return start_error >= 0 && start_error <= tolerance_frames && end_error <= tolerance_frames;
  }
};

/// For every played segment: the majority predicted label over its frames, and the boundary
/// errors of the predicted segment of the played label that overlaps it most.
inline std::vector<segment_match> match_segments(const std::vector<labelled_segment>& played,
                                                 const std::vector<labelled_segment>& predicted) {
  std::vector<segment_match> out;
  for (const auto& p : played) {
    segment_match m;
    m.played = p;
    std::map<int, int> cover;
    int best_overlap = 0;
    for (const auto& q : predicted) {
      const int overlap = std::min(p.last_frame, q.last_frame) - std::max(p.first_frame, q.first_frame) + 1;
      if (overlap <= 0) continue;
      cover[q.label] += overlap;
      if (q.label == p.label && overlap > best_overlap) {
        best_overlap = overlap;
        m.start_error = std::abs(q.first_frame - p.first_frame);
        m.end_error = std::abs(q.last_frame - p.last_frame);
      }
    }
    int most = 0;
    for (const auto& [label, n] : cover)
      if (n > most) most = n, m.majority = label;
    out.push_back(m);
  }
  return out;
}

}  // namespace kintraj::pipeline

#endif  // KINTRAJ_PIPELINE_DECISION_SEGMENTS_HPP
