/// \file
/// The `kintraj._kintraj` extension, second unit: the paper's kinematic descriptor of
/// trajectories and the bag-of-kinematic-words classifier (learn::bow_classifier).

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <set>
#include <shared_mutex>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "kintraj/core/error.hpp"
#include "kintraj/core/trajectory.hpp"
#include "kintraj/kinematics/descriptor.hpp"
#include "kintraj/kinematics/body_frame.hpp"
#include "kintraj/kinematics/path.hpp"
#include "kintraj/learn/bow_classifier.hpp"
#include "kintraj/pipeline/feature_spec.hpp"

namespace kintraj::python {
namespace {

using namespace pybind11::literals;

/// `obj` as a 2-D float64 Eigen matrix (copied); `invalid_argument` naming `what` otherwise.
Eigen::MatrixXd matrix_of(const py::handle& obj, const std::string& what) {
  const py::array a0 = require_array(obj, what);
  const char kind = a0.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw invalid_argument(what + ": expected a real dtype, got " + dtype_text(a0));
  if (a0.ndim() != 2) throw invalid_argument(what + ": expected a 2-D (descriptors, dimension) array, got shape " + shape_text(a0));
  const auto a = py::array_t<double, py::array::forcecast>::ensure(a0);
  const auto r = a.unchecked<2>();
  Eigen::MatrixXd X(r.shape(0), r.shape(1));
  for (py::ssize_t i = 0; i < r.shape(0); ++i)
    for (py::ssize_t j = 0; j < r.shape(1); ++j) X(i, j) = r(i, j);
  if (!X.allFinite()) throw invalid_argument(what + ": holds NaN or infinite values");
  return X;
}

/// The trajectories of a Python iterable of kintraj.Trajectory (copied, with the GIL).
std::vector<trajectory> trajectories_of(const py::handle& obj, const char* what) {
  std::vector<trajectory> out;
  if (!py::hasattr(obj, "__iter__")) throw invalid_argument(std::string(what) + ": expected an iterable of kintraj.Trajectory");
  for (const py::handle t : obj) {
    if (!py::isinstance<trajectory>(t))
      throw invalid_argument(std::string(what) + ": item " + std::to_string(out.size()) + " is a " +
                             py::str(py::type::handle_of(t).attr("__name__")).cast<std::string>() + ", expected kintraj.Trajectory");
    out.push_back(t.cast<const trajectory&>());
  }
  return out;
}

/// One video's features: a 2-D array (one channel) or a list / tuple of them (channels).
learn::video_features video_of(const py::handle& obj, std::size_t index) {
  const std::string what = "video " + std::to_string(index);
  learn::video_features v;
  if (py::isinstance<py::list>(obj) || py::isinstance<py::tuple>(obj)) {
    std::size_t c = 0;
    for (const py::handle ch : obj) v.channels.push_back(matrix_of(ch, what + " channel " + std::to_string(c++)));
    if (v.channels.empty()) throw invalid_argument(what + ": no channels");
  } else {
    v.channels.push_back(matrix_of(obj, what));
  }
  return v;
}

std::vector<learn::video_features> videos_of(const py::handle& obj, const char* what) {
  if (!py::hasattr(obj, "__iter__") || py::isinstance<py::array>(obj))
    throw invalid_argument(std::string(what) + ": expected a list of per-video descriptor arrays (or lists of channel arrays)");
  std::vector<learn::video_features> out;
  for (const py::handle v : obj) out.push_back(video_of(v, out.size()));
  return out;
}

/// Every video has `channels` channels whose non-empty matrices have `cols[c]` columns.
/// `cols[c] < 0` on entry: taken from the first video with rows in that channel.
void check_shapes(const std::vector<learn::video_features>& videos, std::size_t channels, std::vector<Eigen::Index>& cols,
                  const char* what) {
  cols.resize(channels, -1);
  for (std::size_t i = 0; i < videos.size(); ++i) {
    if (videos[i].channels.size() != channels)
      throw invalid_argument(std::string(what) + ": video " + std::to_string(i) + " has " + std::to_string(videos[i].channels.size()) +
                             " channels, expected " + std::to_string(channels));
    for (std::size_t c = 0; c < channels; ++c) {
      const Eigen::MatrixXd& X = videos[i].channels[c];
      if (X.rows() == 0) continue;
      if (cols[c] < 0) cols[c] = X.cols();
      if (X.cols() != cols[c])
        throw invalid_argument(std::string(what) + ": video " + std::to_string(i) + " channel " + std::to_string(c) + " has " +
                               std::to_string(X.cols()) + " columns, expected " + std::to_string(cols[c]));
    }
  }
}

/// learn::bow_classifier with Python-side checks of what the C++ class takes as preconditions.
class py_classifier {
 public:
  explicit py_classifier(learn::classifier_params p) : model_(std::move(p)) { model_.params().codebook.validate(); }
  explicit py_classifier(learn::bow_classifier m) : model_(std::move(m)) {}

  /// labels: ints in [0, C) or strings; class_names: C names (default: the sorted distinct
  /// string labels, or "0".."C-1" for ints).
  void fit(const py::object& videos_obj, const py::object& labels_obj, const py::object& names_obj, const py::object& groups_obj) {
    std::vector<learn::video_features> videos = videos_of(videos_obj, "BowClassifier.fit");
    if (videos.empty()) throw invalid_argument("BowClassifier.fit: no videos");
    const py::list labels_list = py::list(labels_obj);
    if (labels_list.size() != videos.size())
      throw invalid_argument("BowClassifier.fit: " + std::to_string(videos.size()) + " videos but " +
                             std::to_string(labels_list.size()) + " labels");
    std::vector<std::string> names;
    if (!names_obj.is_none()) names = names_obj.cast<std::vector<std::string>>();
    std::vector<int> labels;
    const bool strings = py::isinstance<py::str>(labels_list[0]);
    for (std::size_t i = 0; i < labels_list.size(); ++i)
      if (py::isinstance<py::str>(labels_list[i]) != strings)
        throw invalid_argument("BowClassifier.fit: labels mix strings and other types (label " + std::to_string(i) + ")");
    if (strings && names.empty()) {
      py::list sorted = py::module_::import("builtins").attr("sorted")(py::module_::import("builtins").attr("set")(labels_list));
      names = sorted.cast<std::vector<std::string>>();
    }
    for (std::size_t i = 0; i < labels_list.size(); ++i) {
      const py::handle l = labels_list[i];
      if (strings) {
        const auto s = l.cast<std::string>();
        const auto it = std::find(names.begin(), names.end(), s);
        if (it == names.end()) throw invalid_argument("BowClassifier.fit: label '" + s + "' is not in class_names");
        labels.push_back(static_cast<int>(it - names.begin()));
      } else {
        PyObject* index = PyNumber_Index(l.ptr());  // ints and numpy integers
        if (!index) {
          PyErr_Clear();
          throw invalid_argument("BowClassifier.fit: labels must be ints or strings, label " + std::to_string(i) + " is a " +
                                 py::str(py::type::handle_of(l).attr("__name__")).cast<std::string>());
        }
        labels.push_back(py::reinterpret_steal<py::int_>(index).cast<int>());
      }
    }
    if (!strings) {
      int top = -1;
      for (const int l : labels) {
        if (l < 0) throw invalid_argument("BowClassifier.fit: label " + std::to_string(l) + " is negative");
        top = std::max(top, l);
      }
      if (names.empty())
        for (int c = 0; c <= top; ++c) names.push_back(std::to_string(c));
      if (top >= static_cast<int>(names.size()))
        throw invalid_argument("BowClassifier.fit: label " + std::to_string(top) + " but only " + std::to_string(names.size()) +
                               " class names");
    }
    if (std::set<int>(labels.begin(), labels.end()).size() < 2)
      throw invalid_argument("BowClassifier.fit: the labels hold one class; a classifier needs at least two");
    std::vector<Eigen::Index> cols;
    check_shapes(videos, videos.front().channels.size(), cols, "BowClassifier.fit");
    std::vector<std::string> groups;
    if (!groups_obj.is_none()) {
      for (const py::handle g : groups_obj) groups.push_back(py::str(g).cast<std::string>());  // subject names or numbers
      if (groups.size() != videos.size())
        throw invalid_argument("BowClassifier.fit: " + std::to_string(videos.size()) + " videos but " + std::to_string(groups.size()) +
                               " groups");
    }
    std::vector<const learn::video_features*> ptrs;
    for (const auto& v : videos) ptrs.push_back(&v);
    py::gil_scoped_release nogil;
    const std::unique_lock<std::shared_mutex> lock(mutex_);
    model_.fit(ptrs, labels, std::move(names), groups);
  }

  /// (n, C) SVM decision values and the predicted class indices.
  std::pair<Eigen::MatrixXd, std::vector<int>> scores(const py::object& videos_obj) const {
    std::vector<learn::video_features> videos = videos_of(videos_obj, "BowClassifier.predict");
    py::gil_scoped_release nogil;
    const std::shared_lock<std::shared_mutex> lock(mutex_);
    if (model_.channel_count() == 0) throw invalid_argument("BowClassifier: not fitted (call fit, or BowClassifier.load)");
    std::vector<Eigen::Index> cols;
    for (int c = 0; c < model_.channel_count(); ++c) cols.push_back(model_.normaliser(c).mean().size());
    check_shapes(videos, static_cast<std::size_t>(model_.channel_count()), cols, "BowClassifier.predict");
    Eigen::MatrixXd S(static_cast<Eigen::Index>(videos.size()), static_cast<Eigen::Index>(model_.class_names().size()));
    std::vector<int> labels(videos.size());
    for (std::size_t i = 0; i < videos.size(); ++i) {
      const learn::prediction p = model_.predict(videos[i]);
      S.row(static_cast<Eigen::Index>(i)) = p.scores.transpose();
      labels[i] = p.label;
    }
    return {std::move(S), std::move(labels)};
  }

  /// f(model) under the shared lock (not while a fit runs), waiting without the GIL; f must
  /// not touch Python objects.
  template <class F>
  auto read(F&& f) const {
    py::gil_scoped_release nogil;
    const std::shared_lock<std::shared_mutex> lock(mutex_);
    return f(model_);
  }

 private:
  learn::bow_classifier model_;
  /// A fit (run without the GIL) excludes other fits and the readers.  Always taken after the
  /// GIL is released, so a thread waiting for it never blocks the others' Python code.
  mutable std::shared_mutex mutex_;
};

}  // namespace

void bind_learn(py::module_& m) {
  using kinematics::kinematic_params;
  py::class_<kinematic_params>(m, "KinematicParams",
                               "Parameters of the paper's kinematic descriptor (Castillo et al., Sec. 3; docs/kinematics.md).")
      .def(py::init([](double fps, double smoothing_sigma_frames, double step_m, double min_speed_mps, double min_height_m,
                       bool compress_tails) {
             if (!(fps > 0) || !(step_m > 0) || !(smoothing_sigma_frames >= 0) || !(min_speed_mps >= 0) || !(min_height_m >= 0))
               throw invalid_argument("KinematicParams: fps and step_m must be > 0, the others >= 0");
             return kinematic_params{fps, smoothing_sigma_frames, step_m, min_speed_mps, min_height_m, compress_tails};
           }),
           "fps"_a = 30.0, "smoothing_sigma_frames"_a = 1.5, "step_m"_a = 0.01, "min_speed_mps"_a = 0.05,
           "min_height_m"_a = 2e-4, "compress_tails"_a = true)
      .def_readonly("fps", &kinematic_params::fps)
      .def_readonly("smoothing_sigma_frames", &kinematic_params::smoothing_sigma_frames)
      .def_readonly("step_m", &kinematic_params::step_m)
      .def_readonly("min_speed_mps", &kinematic_params::min_speed_mps)
      .def_readonly("min_height_m", &kinematic_params::min_height_m)
      .def_readonly("compress_tails", &kinematic_params::compress_tails)
      .def("__repr__", [](const kinematic_params& k) {
        return "kintraj.KinematicParams(fps=" + py::repr(py::float_(k.fps)).cast<std::string>() +
               ", smoothing_sigma_frames=" + py::repr(py::float_(k.smoothing_sigma_frames)).cast<std::string>() +
               ", step_m=" + py::repr(py::float_(k.step_m)).cast<std::string>() +
               ", min_speed_mps=" + py::repr(py::float_(k.min_speed_mps)).cast<std::string>() +
               ", min_height_m=" + py::repr(py::float_(k.min_height_m)).cast<std::string>() +
               ", compress_tails=" + (k.compress_tails ? "True" : "False") + ")";
      });

  m.attr("DESCRIPTOR_COLUMNS") = py::make_tuple("speed_mean", "speed_std", "angle_mean", "angle_std", "curvature_mean",
                                                "curvature_std", "torsion_mean", "torsion_std");

  m.def("mirror_parity",
        [](const std::string& features, const std::string& channels, int pyramid) -> py::object {
          pipeline::feature_spec s;
          s.features = features;
          s.channels = channels;
          if (pyramid < 1 || pyramid > 4) throw invalid_argument("mirror_parity: pyramid must be 1 to 4 levels");
          s.pyramid = pyramid;
          const auto p = s.mirror_parity();
          if (!p) return py::none();
          py::list out;
          for (const auto& v : *p) out.append(to_array(Eigen::MatrixXd(v.transpose())).attr("reshape")(-1));
          return out;
        },
        "features"_a = "kin,tshape", "channels"_a = "all", "pyramid"_a = 1,
        "Per channel of those descriptors, the sign (+1 or -1) of each column on the mirror image of the tracks "
        "(pipeline::feature_spec::mirror_parity), for BowClassifier(mirror=..., mirror_parity=...); None for body-frame "
        "features or several channels.");

  m.def("descriptors",
        [](const py::object& tracks_obj, const kinematic_params& k, int window, int stride, int min_points, double depth_sigma) {
          if (window < 0 || (window > 0 && stride < 1)) throw invalid_argument("descriptors: need window >= 0 and stride >= 1");
          if (!(depth_sigma >= 0)) throw invalid_argument("descriptors: depth_sigma_frames must be >= 0");
          const std::vector<trajectory> tracks = trajectories_of(tracks_obj, "descriptors");
          Eigen::MatrixXd X;
          {
            py::gil_scoped_release nogil;
            X = kinematics::descriptor_matrix(kinematics::make_paper_descriptor(k), kinematics::smooth_depth(tracks, depth_sigma),
                                              window, stride, min_points);
          }
          return to_array(X);
        },
        "trajectories"_a, "params"_a = kinematic_params{}, "window"_a = 0, "stride"_a = 1, "min_points"_a = 4,
        "depth_sigma_frames"_a = 0.0,
        "The paper's 8-scalar kinematic descriptor, one row per trajectory (or per window of `window` frames every "
        "`stride` when window > 0) with at least min_points points: (n, 8) float64, columns DESCRIPTOR_COLUMNS (speed "
        "mean, std in m/s; velocity angle mean, std in rad; curvature and torsion mean, std).  depth_sigma_frames > 0 "
        "smooths each track's depth in time first (kinematics::smooth_depth; the dense preset: 3).");

  m.def("shape_descriptors",
        [](const py::object& tracks_obj, int window, int stride, int min_points, double depth_sigma) {
          if (window < 0 || (window > 0 && stride < 1)) throw invalid_argument("shape_descriptors: need window >= 0 and stride >= 1");
          if (!(depth_sigma >= 0)) throw invalid_argument("shape_descriptors: depth_sigma_frames must be >= 0");
          const std::vector<trajectory> tracks = trajectories_of(tracks_obj, "shape_descriptors");
          Eigen::MatrixXd X;
          {
            py::gil_scoped_release nogil;
            X = kinematics::descriptor_matrix(kinematics::displacement_shape<5>{}, kinematics::smooth_depth(tracks, depth_sigma),
                                              window, stride, min_points);
          }
          return to_array(X);
        },
        "trajectories"_a, "window"_a = 0, "stride"_a = 1, "min_points"_a = 6, "depth_sigma_frames"_a = 0.0,
        "Wang et al.'s trajectory shape in camera coordinates (kintraj_gesture's `tshape`): each track cut into 5 "
        "segments, their displacements divided by the sum of their lengths, (n, 15) float64.  The dense preset's "
        "descriptor is numpy.hstack of descriptors(...) and this, both with min_points=6 and depth_sigma_frames=3.");

  m.def("pyramid_descriptors",
        [](const py::object& tracks_obj, int levels, const kinematic_params& k, int window, int stride, int min_points) {
          if (window < 0 || (window > 0 && stride < 1)) throw invalid_argument("pyramid_descriptors: need window >= 0 and stride >= 1");
          const std::vector<trajectory> tracks = trajectories_of(tracks_obj, "pyramid_descriptors");
          std::vector<Eigen::MatrixXd> Xs;
          {
            py::gil_scoped_release nogil;
            Xs = kinematics::pyramid_descriptor_matrices(kinematics::make_paper_descriptor(k), tracks, window, stride, levels,
                                                         min_points);
          }
          py::list out;
          for (const auto& X : Xs) out.append(to_array(X));
          return out;
        },
        "trajectories"_a, "levels"_a, "params"_a = kinematic_params{}, "window"_a = 0, "stride"_a = 1, "min_points"_a = 4,
        "A temporal pyramid of descriptor matrices (2^levels - 1 of them: [0] every window, [1], [2] the first and "
        "second halves of the tracks' span, ...), as kintraj_gesture --pyramid.");

  py::class_<py_classifier>(m, "BowClassifier",
                            "The bag-of-kinematic-words classifier (learn/bow_classifier.hpp): per channel a standardiser "
                            "and a k-means codebook of k words (encoding 'fisher': a Gaussian mixture of `components`); per video the "
                            "word histograms (Fisher vectors); a one-vs-rest SVM whose C "
                            "is chosen by cross-validation inside the training set.")
      .def(py::init([](int k, const std::string& kernel, const std::string& encoding, double soft_sigma, std::vector<double> c_grid,
                       int inner_folds, bool balanced, std::uint64_t seed, int restarts, int max_iterations, Eigen::Index max_samples,
                       int components, const std::string& mirror, const py::object& mirror_parity) {
             learn::classifier_params p;
             p.mirror = learn::mirror_copies_from_string(mirror);
             if (!mirror_parity.is_none())
               for (const py::handle c : mirror_parity) {  // one 1-D array of +-1 per channel
                 const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(c);
                 if (!a || a.ndim() != 1) throw invalid_argument("BowClassifier: mirror_parity must be a list of 1-D arrays, one per channel");
                 p.mirror_parity.emplace_back(Eigen::Map<const Eigen::VectorXd>(a.data(), a.shape(0)));
               }
             if (p.mirror != learn::mirror_copies::off && p.mirror_parity.empty())
               throw invalid_argument("BowClassifier: mirror '" + mirror + "' needs mirror_parity (kintraj.mirror_parity(...))");
             p.codebook.k = k;
             p.codebook.seed = seed;
             p.codebook.restarts = restarts;
             p.codebook.max_iterations = max_iterations;
             p.codebook.max_samples = max_samples;
             p.kernel = learn::kernel_from_string(kernel);
             p.encoding = bow::assignment_from_string(encoding);
             if (!(soft_sigma > 0)) throw invalid_argument("BowClassifier: soft_sigma must be > 0");
             p.soft_sigma = soft_sigma;
             if (components < 1) throw invalid_argument("BowClassifier: components must be >= 1");
             p.mixture.k = components;
             if (c_grid.empty()) throw invalid_argument("BowClassifier: c_grid is empty");
             for (const double c : c_grid)
               if (!(c > 0)) throw invalid_argument("BowClassifier: every C of c_grid must be > 0");
             p.c_grid = std::move(c_grid);
             if (inner_folds < 2) throw invalid_argument("BowClassifier: inner_folds must be >= 2");
             p.inner_folds = inner_folds;
             p.balanced = balanced;
             return std::make_unique<py_classifier>(std::move(p));
           }),
           "k"_a = 250, "kernel"_a = "chi2", "encoding"_a = "hard", "soft_sigma"_a = 1.0,
           "c_grid"_a = std::vector<double>{0.1, 1, 10, 100, 1000}, "inner_folds"_a = 3, "balanced"_a = true, "seed"_a = 1,
           "restarts"_a = 3, "max_iterations"_a = 100, "max_samples"_a = 100000, "components"_a = 16, "mirror"_a = "off",
           "mirror_parity"_a = py::none())
      .def("fit", [](py::object self, const py::object& videos, const py::object& labels, const py::object& names,
                     const py::object& groups) {
             self.cast<py_classifier&>().fit(videos, labels, names, groups);
             return self;
           }, "videos"_a, "labels"_a, "class_names"_a = py::none(), "groups"_a = py::none(),
           "Fits on per-video descriptor arrays (each (n_i, d), or a list of channel arrays).  labels: ints in [0, C) or "
           "strings (class_names default to their sorted distinct values).  groups: one per video (the subjects), "
           "needed by mirror='select'.  Returns self.")
      .def("decision_function", [](const py_classifier& c, const py::object& v) { return to_array(c.scores(v).first); }, "videos"_a,
           "(n, C) SVM decision values, columns in class_names order.")
      .def("predict", [](const py_classifier& c, const py::object& v) {
             const auto labels = c.scores(v).second;
             py::array_t<std::int64_t> out(static_cast<py::ssize_t>(labels.size()));
             for (std::size_t i = 0; i < labels.size(); ++i) out.mutable_data()[i] = labels[i];
             return out;
           }, "videos"_a, "Predicted class indices (int64), into class_names.")
      .def("histogram", [](const py_classifier& c, const py::object& v) {
             const learn::video_features f = video_of(v, 0);
             const Eigen::VectorXd h = c.read([&](const learn::bow_classifier& m) {
               if (m.channel_count() == 0) throw invalid_argument("BowClassifier: not fitted (call fit, or BowClassifier.load)");
               std::vector<Eigen::Index> cols;
               for (int ch = 0; ch < m.channel_count(); ++ch) cols.push_back(m.normaliser(ch).mean().size());
               check_shapes({f}, static_cast<std::size_t>(m.channel_count()), cols, "BowClassifier.histogram");
               return Eigen::VectorXd(m.histogram(f));
             });
             return to_array(h.transpose());
           }, "video"_a, "The kernel-ready (1, total words) feature vector of one video.")
      .def_property_readonly("class_names", [](const py_classifier& c) { return c.read([](const auto& m) { return m.class_names(); }); })
      .def_property_readonly("chosen_c", [](const py_classifier& c) { return c.read([](const auto& m) { return m.chosen_c(); }); })
      .def_property_readonly("mirrored", [](const py_classifier& c) { return c.read([](const auto& m) { return m.mirrored(); }); },
                             "True when the last fit trained on the mirror images too (mirror 'on', or 'select' chose them).")
      .def_property_readonly("notes", [](const py_classifier& c) { return c.read([](const auto& m) { return m.notes(); }); },
                             "What the last fit had to change or chose (a clamped codebook, mirror select's choice).")
      .def_property_readonly("channel_count", [](const py_classifier& c) { return c.read([](const auto& m) { return m.channel_count(); }); })
      .def_property_readonly("fingerprint", [](const py_classifier& c) { return c.read([](const auto& m) { return m.fingerprint(); }); },
                             "FNV-1a hash of every fitted number: equal fingerprints mean equal models.")
      .def("save", [](const py_classifier& c, const std::filesystem::path& p) {
             c.read([&](const learn::bow_classifier& m) {
               m.save(p);
               return 0;
             });
           }, "path"_a, "Saves the model file (atomically; format by extension, e.g. .yml).")
      .def_static("load", [](const std::filesystem::path& p) {
             py::gil_scoped_release nogil;
             return std::make_unique<py_classifier>(learn::bow_classifier::load(p));
           }, "path"_a, "Loads a model file written by save or kintraj_gesture train.");
}

}  // namespace kintraj::python
