#ifndef KINTRAJ_PYTHON_BINDINGS_HPP
#define KINTRAJ_PYTHON_BINDINGS_HPP

/// \file
/// What the three translation units of the `kintraj._kintraj` extension share: the module's
/// conventions, and the entry point of the second unit.
///
/// Conventions: numpy arrays in and out; images are (H, W) float32 views of the frame's
/// own planes (no copy), trajectories' points (N, 3) float64 and pixels (N, 2) float32 views
/// of the trajectory; arrays handed in are viewed when their dtype and layout allow and
/// refused with `ValueError` naming the argument when their dtype or shape is wrong.
/// Errors: kintraj::invalid_argument -> ValueError, kintraj::file_error -> kintraj.FileError
/// (an OSError whose `path` is the file), any other kintraj::error or cv::Exception ->
/// RuntimeError; every message is the library's `what()`.  Every call that solves, tracks,
/// reads files or fits runs without the GIL.

#include <string>

#include <Eigen/Core>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "kintraj/core/error.hpp"

namespace kintraj::python {

namespace py = pybind11;

/// Binds kinematic descriptors and the bag-of-words classifier (learn_bindings.cpp) into `m`;
/// needs `kintraj.Trajectory` bound first.
void bind_learn(py::module_& m);

/// Binds one video's extraction (extraction_bindings.cpp: `extract_video`, `extraction_settings`) into `m`.
void bind_extraction(py::module_& m);

/// "(375, 450)": an array's shape for error messages.
inline std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

/// The dtype's name ("float64") for error messages.
inline std::string dtype_text(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

/// `obj` as a numpy array; `invalid_argument` naming `what` when it is not one.
inline py::array require_array(const py::handle& obj, const std::string& what) {
  if (!py::isinstance<py::array>(obj))
    throw invalid_argument(what + ": expected a numpy array, got " + py::str(py::type::handle_of(obj).attr("__name__")).cast<std::string>());
  return py::reinterpret_borrow<py::array>(obj);
}

/// A row-major float64 numpy copy of `X` (descriptor matrices, histograms, scores).
inline py::array_t<double> to_array(const Eigen::MatrixXd& X) {
  py::array_t<double> out({static_cast<py::ssize_t>(X.rows()), static_cast<py::ssize_t>(X.cols())});
  auto r = out.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < X.rows(); ++i)
    for (Eigen::Index j = 0; j < X.cols(); ++j) r(i, j) = X(i, j);
  return out;
}

}  // namespace kintraj::python

#endif  // KINTRAJ_PYTHON_BINDINGS_HPP
