/// \file
/// The `kintraj._kintraj` extension, first unit: errors, cameras, frames, images, sequences,
/// scene flow and tracking.  The second unit (learn_bindings.cpp) binds descriptors and the
/// classifier.  Conventions in bindings.hpp; the Python API in python/kintraj/__init__.py.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <pybind11/pybind11.h>
#include <pybind11/numpy.h>
#include <pybind11/operators.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "bindings.hpp"
#include "kintraj/core/camera.hpp"
#include "kintraj/core/error.hpp"
#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/core/trajectory.hpp"
#include "kintraj/flow/estimate_scene_flow.hpp"
#include "kintraj/flow/occlusion.hpp"
#include "kintraj/io/camera_io.hpp"
#include "kintraj/io/frame_io.hpp"
#include "kintraj/io/sequence.hpp"
#include "kintraj/io/vector_frame_source.hpp"
#include "kintraj/opencv/convert.hpp"
#include "kintraj/opencv/threads.hpp"
#include "kintraj/pipeline/track_video.hpp"

namespace kintraj::python {
namespace {

using namespace pybind11::literals;
using camera = pinhole_camera<double>;

static_assert(sizeof(rgb8) == 3, "rgb8 must be three packed bytes to be viewed as (H, W, 3) uint8");
static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double) && sizeof(Eigen::Vector2f) == 2 * sizeof(float),
              "trajectory points must be packed to be viewed as (N, 3) and (N, 2) arrays");

/// A frame as Python holds it.  Class invariant: when `owners` is not None, the frame's
/// planes view the memory of the numpy arrays it holds (kept alive as long as the frame);
/// otherwise the frame owns its pixels.  `read_only`: a viewed array was not writeable, so the
/// views handed out are not either.
struct py_frame {
  rgbd_frame frame;
  py::object owners = py::none();
  bool read_only = false;
};

/// A non-owning copy of `f`: its planes view `f`'s (cheap to copy; `f` must outlive it).
rgbd_frame view_of(const rgbd_frame& f) {
  rgbd_frame v;
  auto view = [](const auto& im) {
    using T = typename std::decay_t<decltype(im)>::value_type;
    return image<T>::view(const_cast<T*>(im.data()), im.width(), im.height(), im.stride());
  };
  v.intensity = view(f.intensity);
  v.depth_m = view(f.depth_m);
  if (!f.colour.empty()) v.colour = view(f.colour);
  v.camera = f.camera;
  v.timestamp_s = f.timestamp_s;
  return v;
}

/// A numpy view of a plane of `owner` (its base keeps `owner` alive).
template <class T>
py::array plane_array(const image<T>& im, py::handle owner, bool read_only) {
  const auto h = static_cast<py::ssize_t>(im.height()), w = static_cast<py::ssize_t>(im.width());
  const auto row = static_cast<py::ssize_t>(im.stride() * static_cast<std::ptrdiff_t>(sizeof(T)));
  py::array a;
  if constexpr (std::is_same_v<T, rgb8>)
    a = py::array_t<std::uint8_t>({h, w, py::ssize_t(3)}, {row, py::ssize_t(3), py::ssize_t(1)},
                                  reinterpret_cast<const std::uint8_t*>(im.data()), owner);
  else
    a = py::array_t<T>({h, w}, {row, static_cast<py::ssize_t>(sizeof(T))}, im.data(), owner);
  if (read_only) a.attr("setflags")("write"_a = false);
  return a;
}

/// `a` (a 2-D array of T, or (H, W, 3) uint8 for rgb8) as an image viewing its memory when
/// the layout allows (T's dtype, aligned, elements contiguous in rows), else viewing a
/// C-contiguous copy; the array viewed is appended to `keep`.  Throws `invalid_argument`
/// naming `what` on a wrong dtype or number of dimensions.
template <class T>
image<T> image_of_array(const py::handle& obj, const std::string& what, const char* dtype_name, py::list& keep,
                        bool& read_only) {
  constexpr bool colour = std::is_same_v<T, rgb8>;
  using element = std::conditional_t<colour, std::uint8_t, T>;
  py::array a = require_array(obj, what);
  if (!py::isinstance<py::array_t<element>>(a))
    throw invalid_argument(what + ": expected dtype " + dtype_name + ", got " + dtype_text(a) +
                           (colour ? "" : " (convert with .astype(np.float32))"));
  if (a.ndim() != (colour ? 3 : 2) || (colour && a.shape(2) != 3))
    throw invalid_argument(what + ": expected shape " + (colour ? "(H, W, 3)" : "(H, W)") + ", got " + shape_text(a));
  const py::ssize_t h = a.shape(0), w = a.shape(1);
  const py::ssize_t px = colour ? 3 : static_cast<py::ssize_t>(sizeof(T));
  const bool packed_row = (w <= 1 || a.strides(1) == px) && (!colour || a.strides(2) == 1);
  const bool rows_ok = h <= 1 || (a.strides(0) >= w * px && a.strides(0) % px == 0);
  const bool aligned = reinterpret_cast<std::uintptr_t>(a.data()) % alignof(T) == 0;
  if (!(packed_row && rows_ok && aligned))
    a = py::array_t<element, py::array::c_style | py::array::forcecast>::ensure(a);
  if (!a.writeable()) read_only = true;
  keep.append(a);
  const std::ptrdiff_t stride = h <= 1 ? w : static_cast<std::ptrdiff_t>(a.strides(0) / px);
  return image<T>::view(static_cast<T*>(const_cast<void*>(a.data())), static_cast<int>(w), static_cast<int>(h),
                        std::max<std::ptrdiff_t>(stride, w));
}

/// A frame viewing numpy arrays: intensity and depth (H, W) float32 (depth in metres, NaN =
/// missing), optional colour (H, W, 3) uint8 R, G, B.  Validated (`rgbd_frame::validate`).
std::unique_ptr<py_frame> frame_from_arrays(const py::object& intensity, const py::object& depth, const camera& cam,
                                            const py::object& colour, double timestamp_s) {
  auto f = std::make_unique<py_frame>();
  py::list keep;
  f->frame.intensity = image_of_array<float>(intensity, "Frame: intensity", "float32", keep, f->read_only);
  f->frame.depth_m = image_of_array<float>(depth, "Frame: depth", "float32", keep, f->read_only);
  if (!colour.is_none()) f->frame.colour = image_of_array<rgb8>(colour, "Frame: colour", "uint8", keep, f->read_only);
  f->frame.camera = cam;
  f->frame.timestamp_s = timestamp_s;
  f->owners = keep;
  f->frame.validate();
  return f;
}

/// A C-contiguous view of `a` as a cv::Mat of `type` (a copy only when `a` is not contiguous).
cv::Mat mat_of_array(py::array& a, int type) {
  a = py::array::ensure(a, py::array::c_style);
  return cv::Mat(static_cast<int>(a.shape(0)), static_cast<int>(a.shape(1)), type, const_cast<void*>(a.data()));
}

/// A frame converted from sensor-style arrays, as `read_frame` converts files: colour
/// (H, W, 3) uint8 R, G, B or (H, W) uint8 grey, depth (H, W) uint16 in 1 / depth_scale
/// metres with 0 = missing.  The frame owns its planes.
std::unique_ptr<py_frame> frame_from_sensor(const py::object& colour_obj, const py::object& depth_obj, const camera& cam,
                                            double timestamp_s) {
  py::array colour = require_array(colour_obj, "Frame.from_sensor: colour");
  py::array depth = require_array(depth_obj, "Frame.from_sensor: depth");
  if (!py::isinstance<py::array_t<std::uint8_t>>(colour))
    throw invalid_argument("Frame.from_sensor: colour: expected dtype uint8, got " + dtype_text(colour));
  if (!(colour.ndim() == 2 || (colour.ndim() == 3 && colour.shape(2) == 3)))
    throw invalid_argument("Frame.from_sensor: colour: expected shape (H, W, 3) or (H, W), got " + shape_text(colour));
  if (!py::isinstance<py::array_t<std::uint16_t>>(depth))
    throw invalid_argument("Frame.from_sensor: depth: expected dtype uint16 (units of 1 / depth_scale metres), got " +
                           dtype_text(depth));
  if (depth.ndim() != 2) throw invalid_argument("Frame.from_sensor: depth: expected shape (H, W), got " + shape_text(depth));
  if (depth.shape(0) != colour.shape(0) || depth.shape(1) != colour.shape(1))
    throw invalid_argument("Frame.from_sensor: colour is " + shape_text(colour) + " but depth is " + shape_text(depth));
  cam.validate();
  const cv::Mat c = mat_of_array(colour, colour.ndim() == 3 ? CV_8UC3 : CV_8UC1);
  const cv::Mat d = mat_of_array(depth, CV_16UC1);
  auto f = std::make_unique<py_frame>();
  cv::Mat bgr = c;
  if (c.channels() == 3) cv::cvtColor(c, bgr, cv::COLOR_RGB2BGR);
  try {
    f->frame = make_rgbd_frame(bgr, d, cam, "colour", "depth");
  } catch (const file_error& e) {  // arrays, not files: a precondition on the arguments
    throw invalid_argument(std::string("Frame.from_sensor: ") + e.what());
  }
  f->frame.timestamp_s = timestamp_s;
  return f;
}

/// An image file as a numpy array (a copy): (H, W) or (H, W, C), uint8 / uint16 / float32,
/// colour channels in R, G, B(, A) order.
py::array read_image(const std::filesystem::path& path) {
  cv::Mat m;
  {
    py::gil_scoped_release nogil;
    m = io::read_image_file(path);
    if (m.channels() == 3) cv::cvtColor(m, m, cv::COLOR_BGR2RGB);
    else if (m.channels() == 4) cv::cvtColor(m, m, cv::COLOR_BGRA2RGBA);
  }
  py::dtype dt;
  switch (m.depth()) {
    case CV_8U: dt = py::dtype::of<std::uint8_t>(); break;
    case CV_16U: dt = py::dtype::of<std::uint16_t>(); break;
    case CV_32F: dt = py::dtype::of<float>(); break;
    default: throw file_error(path, "image of a depth kintraj does not convert (" + kintraj::detail::mat_description(m) + ")");
  }
  std::vector<py::ssize_t> shape{m.rows, m.cols};
  if (m.channels() > 1) shape.push_back(m.channels());
  py::array out(dt, shape);
  const std::size_t row = m.cols * m.elemSize();
  for (int y = 0; y < m.rows; ++y)
    std::memcpy(static_cast<char*>(out.mutable_data()) + static_cast<std::size_t>(y) * row, m.ptr(y), row);
  return out;
}

/// A sequence folder (folder or TUM layout).  Frames are read on demand; `mutex` serialises
/// the reads (the sequence remembers the first frame's size to check the others).
struct py_sequence {
  io::rgbd_sequence sequence;
  std::mutex mutex;

  py_sequence(const std::filesystem::path& folder, const io::sequence_options& o) : sequence(folder, o) {}

  std::size_t index(py::ssize_t i) const {
    const auto n = static_cast<py::ssize_t>(sequence.size());
    if (i < -n || i >= n) throw py::index_error("Sequence: frame " + std::to_string(i) + " of a " + std::to_string(n) + "-frame sequence");
    return static_cast<std::size_t>(i < 0 ? i + n : i);
  }
  std::unique_ptr<py_frame> frame(std::size_t i) {
    auto f = std::make_unique<py_frame>();
    py::gil_scoped_release nogil;
    const std::lock_guard<std::mutex> lock(mutex);
    f->frame = sequence.frame(i);
    return f;
  }
  /// A fresh copy at its first frame (a frame source of its own).
  io::rgbd_sequence fresh() {
    const std::lock_guard<std::mutex> lock(mutex);
    io::rgbd_sequence s = sequence;
    s.seek(0);
    return s;
  }
};

/// The scene flow from `t` to `t1` as (H, W, 3) float32 metres per frame (vx, vy, vz; NaN =
/// no estimate).  The solver stores three planes, so the result is one interleaving copy.
py::array_t<float> scene_flow(const py_frame& t, const py_frame& t1, const std::string& preset, bool occlusion_fill) {
  const flow::preset p = flow::preset_from_string(preset);
  scene_flow_field v;
  {
    py::gil_scoped_release nogil;
    if (occlusion_fill) {
      auto solver = flow::make_solver(p);
      v = flow::solve_with_occlusion_fill(solver, t.frame, t1.frame).flow;
    } else {
      v = flow::estimate_scene_flow(t.frame, t1.frame, p);
    }
  }
  const auto h = static_cast<py::ssize_t>(v.height()), w = static_cast<py::ssize_t>(v.width());
  py::array_t<float> out({h, w, py::ssize_t(3)});
  float* o = out.mutable_data();
  for (int y = 0; y < v.height(); ++y)
    for (int x = 0; x < v.width(); ++x, o += 3) {
      o[0] = v.vx(x, y);
      o[1] = v.vy(x, y);
      o[2] = v.vz(x, y);
    }
  return out;
}

std::string camera_repr(const camera& c) {
  return "kintraj.Camera(fx=" + py::repr(py::float_(c.fx)).cast<std::string>() + ", fy=" + py::repr(py::float_(c.fy)).cast<std::string>() +
         ", cx=" + py::repr(py::float_(c.cx)).cast<std::string>() + ", cy=" + py::repr(py::float_(c.cy)).cast<std::string>() +
         ", depth_scale=" + py::repr(py::float_(c.depth_scale)).cast<std::string>() + ")";
}

/// Trajectories of a Sequence or of an iterable of Frames (scene flow + dense tracker,
/// pipeline::track_video).
py::list track_source(const py::object& source, const pipeline::video_tracking_params& p) {
  std::vector<trajectory> tracks;
  if (py::isinstance<py_sequence>(source)) {
    io::rgbd_sequence seq = source.cast<py_sequence&>().fresh();
    py::gil_scoped_release nogil;
    tracks = pipeline::track_video(seq, p);
  } else {
    if (!py::hasattr(source, "__iter__"))
      throw invalid_argument("track: expected a kintraj.Sequence or an iterable of kintraj.Frame, got " +
                             py::str(py::type::handle_of(source).attr("__name__")).cast<std::string>());
    std::vector<rgbd_frame> frames;
    py::list held;  // the Frames stay alive while their views are tracked
    for (const py::handle item : source) {
      if (!py::isinstance<py_frame>(item))
        throw invalid_argument("track: item " + std::to_string(frames.size()) + " is a " +
                               py::str(py::type::handle_of(item).attr("__name__")).cast<std::string>() +
                               ", expected kintraj.Frame");
      const rgbd_frame& f = item.cast<const py_frame&>().frame;
      if (!frames.empty() && !(f.camera == frames.front().camera))  // a frame-source law
        throw invalid_argument("track: frame " + std::to_string(frames.size()) + " has another camera than frame 0 (" +
                               camera_repr(f.camera) + " vs " + camera_repr(frames.front().camera) + ")");
      held.append(item);
      frames.push_back(view_of(f));
    }
    io::vector_frame_source src(std::move(frames));
    py::gil_scoped_release nogil;
    tracks = pipeline::track_video(src, p);
  }
  py::list out;
  for (auto& t : tracks) out.append(py::cast(std::move(t)));
  return out;
}

/// A trajectory from numpy arrays (copied: the library stores a vector of points).
trajectory trajectory_from_arrays(const py::object& points_obj, const py::object& pixels_obj, int start_frame,
                                  std::int64_t id) {
  const py::array p0 = require_array(points_obj, "Trajectory: points");
  if (p0.dtype().kind() != 'f' && p0.dtype().kind() != 'i' && p0.dtype().kind() != 'u')
    throw invalid_argument("Trajectory: points: expected a real dtype, got " + dtype_text(p0));
  if (p0.ndim() != 2 || p0.shape(1) != 3)
    throw invalid_argument("Trajectory: points: expected shape (N, 3), got " + shape_text(p0));
  const auto p = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(p0);
  trajectory t;
  t.id = id;
  t.start_frame = start_frame;
  const auto pr = p.unchecked<2>();
  for (py::ssize_t i = 0; i < pr.shape(0); ++i) t.points.emplace_back(pr(i, 0), pr(i, 1), pr(i, 2));
  if (!pixels_obj.is_none()) {
    const py::array q0 = require_array(pixels_obj, "Trajectory: pixels");
    if (q0.ndim() != 2 || q0.shape(1) != 2 || q0.shape(0) != p.shape(0))
      throw invalid_argument("Trajectory: pixels: expected shape (" + std::to_string(p.shape(0)) + ", 2) like the points, got " +
                             shape_text(q0));
    const auto q = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(q0);
    const auto qr = q.unchecked<2>();
    for (py::ssize_t i = 0; i < qr.shape(0); ++i) t.pixels.emplace_back(qr(i, 0), qr(i, 1));
  }
  return t;
}

void bind_core(py::module_& m) {
  py::class_<camera>(m, "Camera", "A pinhole camera: focal lengths fx, fy and principal point cx, cy in pixels, and the "
                                  "depth scale of its 16-bit depth images in units per metre (1000: millimetres).")
      .def(py::init([](double fx, double fy, double cx, double cy, double depth_scale) {
             camera c{fx, fy, cx, cy, depth_scale};
             c.validate();
             return c;
           }),
           "fx"_a, "fy"_a, "cx"_a, "cy"_a, "depth_scale"_a = 1000.0)
      .def_static("kinect_v1", [] { return kinect_v1_camera<double>(); }, "The Kinect v1 defaults (525, 525, 319.5, 239.5, 1000).")
      .def_readonly("fx", &camera::fx)
      .def_readonly("fy", &camera::fy)
      .def_readonly("cx", &camera::cx)
      .def_readonly("cy", &camera::cy)
      .def_readonly("depth_scale", &camera::depth_scale)
      .def("back_project", [](const camera& c, double u, double v, double z) {
             const auto X = c.back_project(u, v, z);
             return py::make_tuple(X.x(), X.y(), X.z());
           }, "u"_a, "v"_a, "z"_a, "The 3-D point (metres) seen at pixel (u, v) with depth z metres.")
      .def("project", [](const camera& c, double x, double y, double z) {
             if (!(z > 0)) throw invalid_argument("Camera.project: z must be > 0, got " + std::to_string(z));
             const auto p = c.project({x, y, z});
             return py::make_tuple(p.x(), p.y());
           }, "x"_a, "y"_a, "z"_a, "The pixel of the point (x, y, z) metres, z > 0.")
      .def(py::self == py::self)
      .def("__repr__", &camera_repr);

  m.def("read_camera", [](const std::filesystem::path& p) { return io::read_camera(p); }, "path"_a,
        "Reads camera.yaml (OpenCV FileStorage with fx fy cx cy depth_scale).");
  m.def("write_camera", [](const std::filesystem::path& p, const camera& c) { io::write_camera(p, c); }, "path"_a, "camera"_a,
        "Writes camera.yaml atomically.");

  py::class_<py_frame>(m, "Frame",
                       "A registered RGB-D frame: intensity in [0, 1] and depth in metres (NaN = missing) as (H, W) "
                       "float32 arrays that view the frame's memory.")
      .def(py::init(&frame_from_arrays), "intensity"_a, "depth"_a, "camera"_a, "colour"_a = py::none(),
           "timestamp"_a = std::numeric_limits<double>::quiet_NaN(),
           "A frame viewing numpy arrays (no copy when they are float32 with packed rows): intensity and depth (H, W) "
           "float32, depth in metres with NaN = missing, optional colour (H, W, 3) uint8 RGB.  Raises ValueError on a "
           "wrong dtype or shape, or values outside the frame's invariants.")
      .def_static("from_sensor", &frame_from_sensor, "colour"_a, "depth"_a, "camera"_a,
                  "timestamp"_a = std::numeric_limits<double>::quiet_NaN(),
                  "A frame converted as read_frame converts files: colour (H, W, 3) uint8 RGB or (H, W) grey, depth (H, W) "
                  "uint16 in units of 1 / camera.depth_scale metres, 0 = missing.")
      .def_property_readonly("intensity", [](py::object self) {
             const auto& f = self.cast<const py_frame&>();
             return plane_array(f.frame.intensity, self, f.read_only);
           }, "(H, W) float32 view, grey level in [0, 1].")
      .def_property_readonly("depth", [](py::object self) {
             const auto& f = self.cast<const py_frame&>();
             return plane_array(f.frame.depth_m, self, f.read_only);
           }, "(H, W) float32 view, metres along the optical axis, NaN = no measurement.")
      .def_property_readonly("colour", [](py::object self) -> py::object {
             const auto& f = self.cast<const py_frame&>();
             if (f.frame.colour.empty()) return py::none();
             return plane_array(f.frame.colour, self, f.read_only);
           }, "(H, W, 3) uint8 RGB view, or None.")
      .def_property_readonly("camera", [](const py_frame& f) { return f.frame.camera; })
      .def_property_readonly("timestamp", [](const py_frame& f) { return f.frame.timestamp_s; }, "Seconds, NaN if unknown.")
      .def_property_readonly("width", [](const py_frame& f) { return f.frame.width(); })
      .def_property_readonly("height", [](const py_frame& f) { return f.frame.height(); })
      .def_property_readonly("shape", [](const py_frame& f) { return py::make_tuple(f.frame.height(), f.frame.width()); })
      .def_property_readonly("owns_memory", [](const py_frame& f) { return f.owners.is_none(); },
                             "False when the frame views numpy arrays it was built from.")
      .def("valid_depth_count", [](const py_frame& f) { return f.frame.valid_depth_count(); })
      .def("__repr__", [](const py_frame& f) {
        return "<kintraj.Frame " + std::to_string(f.frame.width()) + "x" + std::to_string(f.frame.height()) + ">";
      });

  m.def("read_frame",
        [](const std::filesystem::path& colour, const std::filesystem::path& depth, const camera& cam) {
          auto f = std::make_unique<py_frame>();
          py::gil_scoped_release nogil;
          f->frame = io::read_rgbd_frame(colour, depth, cam);
          return f;
        },
        "rgb_path"_a, "depth_path"_a, "camera"_a,
        "Reads a frame from a colour (or grey) image and a 16-bit depth image in units of 1 / camera.depth_scale metres "
        "(0 = missing).  Raises kintraj.FileError (an OSError) naming the file that is missing or unreadable.");
  m.def("read_image", &read_image, "path"_a,
        "An image file as a numpy array (a copy), as stored: uint8, uint16 or float32, colour in RGB order.");

  py::class_<py_sequence>(m, "Sequence",
                          "An RGB-D sequence folder (rgb/ + depth/ folders, or the TUM layout), frames read on demand.")
      .def(py::init([](const std::filesystem::path& folder, std::optional<camera> cam, std::optional<std::string> sensor,
                       std::optional<double> fps) {
             io::sequence_options o;
             o.camera = cam;
             o.sensor = sensor;
             o.fps = fps;
             py::gil_scoped_release nogil;
             return std::make_unique<py_sequence>(folder, o);
           }),
           "folder"_a, "camera"_a = py::none(), "sensor"_a = py::none(), "fps"_a = py::none(),
           "Opens a sequence; the camera is `camera`, else the nearest camera.yaml in the folder or above it, else the "
           "named `sensor` (kinect-v1, tum, kinect-v2) scaled to the frame size, else TUM's defaults for the TUM layout; "
           "anything else raises FileError.  The frame rate is `fps`, else camera.yaml's, the TUM timestamps' or the "
           "sensor's (`setup` says which).")
      .def("__len__", [](const py_sequence& s) { return s.sequence.size(); })
      .def("__getitem__", [](py_sequence& s, py::ssize_t i) { return s.frame(s.index(i)); }, "i"_a)
      .def_property_readonly("camera", [](const py_sequence& s) { return s.sequence.camera(); })
      .def_property_readonly("folder", [](const py_sequence& s) { return s.sequence.folder(); })
      .def_property_readonly("camera_file", [](const py_sequence& s) { return s.sequence.camera_file(); })
      .def_property_readonly("fps", [](const py_sequence& s) { return s.sequence.fps(); }, "Frames per second.")
      .def_property_readonly("setup", [](const py_sequence& s) { return s.sequence.setup(); },
                             "One line: frames, size, intrinsics, depth scale, frame rate and where each came from.")
      .def_property_readonly("timestamps", [](const py_sequence& s) {
             std::vector<double> t;
             for (std::size_t i = 0; i < s.sequence.size(); ++i) t.push_back(s.sequence.timestamp(i));
             return t;
           }, "Seconds per frame.")
      .def("files", [](const py_sequence& s, py::ssize_t i) {
             const auto& f = s.sequence.files(s.index(i));
             return py::make_tuple(f.colour, f.depth);
           }, "i"_a, "(colour path, depth path) of frame i.")
      .def("__repr__", [](const py_sequence& s) {
        return "<kintraj.Sequence " + s.sequence.folder().string() + ", " + std::to_string(s.sequence.size()) + " frames>";
      });

  m.def("scene_flow", &scene_flow, "frame_t"_a, "frame_t1"_a, "preset"_a = "balanced", py::kw_only(), "occlusion_fill"_a = false,
        "The scene flow from frame_t to frame_t1 as an (H, W, 3) float32 array of (vx, vy, vz) metres per frame in the "
        "camera frame of frame_t; NaN where there is no estimate.  preset: fast, realtime, balanced or accurate.  "
        "occlusion_fill: also solve frame_t1 -> frame_t and give the pixels where the two flows disagree (occlusions, "
        "outliers) the flow of the consistent pixels at their depth nearby (twice the time; docs/scene_flow.md, "
        "\"Occlusions\").");
  m.def("run_opencv_on_openmp", &kintraj::run_opencv_on_openmp,
        "Puts OpenCV's parallel loops (DIS, resize, SIFT, ...) on OpenMP's threads, the pool the solver and the tracker "
        "run on; True if done, False in a build without OpenMP.  Process-wide: call it once, before other work and "
        "before starting threads.  The realtime preset's DIS start then uses every core instead of waiting for the "
        "solver's threads (docs/performance.md, \"One thread pool\"); results are unchanged.  Not with "
        "OMP_WAIT_POLICY=passive (every OpenCV loop would wake sleeping threads).");

  py::class_<trajectory>(m, "Trajectory",
                         "A point followed through frames start_frame, start_frame + 1, ...: points (N, 3) metres and "
                         "pixels (N, 2) as views of the trajectory.")
      .def(py::init(&trajectory_from_arrays), "points"_a, "pixels"_a = py::none(), "start_frame"_a = 0, "id"_a = 0,
           "A trajectory from (N, 3) points in metres and optional (N, 2) pixels (copied).")
      .def_readonly("id", &trajectory::id)
      .def_readonly("start_frame", &trajectory::start_frame)
      .def_property_readonly("end_frame", &trajectory::end_frame, "One past the last frame.")
      .def_property_readonly("points", [](py::object self) {
             const auto& t = self.cast<const trajectory&>();
             if (t.points.empty()) return py::array_t<double>(std::vector<py::ssize_t>{0, 3});
             return py::array_t<double>({static_cast<py::ssize_t>(t.points.size()), py::ssize_t(3)},
                                        {static_cast<py::ssize_t>(sizeof(Eigen::Vector3d)), static_cast<py::ssize_t>(sizeof(double))},
                                        t.points.front().data(), self);
           }, "(N, 3) float64 view: 3-D positions in metres, camera frame.")
      .def_property_readonly("pixels", [](py::object self) -> py::object {
             const auto& t = self.cast<const trajectory&>();
             if (t.pixels.empty()) return py::none();
             return py::array_t<float>({static_cast<py::ssize_t>(t.pixels.size()), py::ssize_t(2)},
                                       {static_cast<py::ssize_t>(sizeof(Eigen::Vector2f)), static_cast<py::ssize_t>(sizeof(float))},
                                       t.pixels.front().data(), self);
           }, "(N, 2) float32 view: image positions (x, y) in pixels, or None when unknown.")
      .def("__len__", &trajectory::size)
      .def("__repr__", [](const trajectory& t) {
        return "<kintraj.Trajectory id=" + std::to_string(t.id) + " frames " + std::to_string(t.start_frame) + ".." +
               std::to_string(t.end_frame()) + ">";
      });

  const pipeline::video_tracking_params tracking_default{};
  m.def("track",
        [](const py::object& source, const std::string& flow_preset, int stride_px, double min_eigen_quality, int length,
           int min_length, double min_spread_m, double max_step_m, double max_fb_error_m, bool warm_start, bool noise_aware,
           bool calibrate_noise, bool static_camera, bool seed_test, int max_width) {
          pipeline::video_tracking_params p;
          p.flow_preset = flow::preset_from_string(flow_preset);
          p.sampling.stride_px = stride_px;
          p.sampling.min_eigen_quality = min_eigen_quality;
          p.pruning.length = length;
          p.pruning.min_length = min_length;
          p.pruning.min_spread_m = min_spread_m;
          p.pruning.max_step_m = max_step_m;
          p.pruning.max_fb_error_m = max_fb_error_m;
          p.pruning.validate();
          p.warm_start = warm_start;
          p.noise_aware = noise_aware ? std::optional<track::noise_static_test>(track::noise_static_test{}) : std::nullopt;
          p.calibrate_noise = calibrate_noise;
          if (static_camera && warm_start) throw invalid_argument("track: static_camera and warm_start do not combine");
          if (static_camera) p.static_camera = flow::motion_region_params{};
          p.seed_test = seed_test ? std::optional<track::seed_pixel_test>(track::seed_pixel_test{}) : std::nullopt;
          p.max_width = max_width;
          p.validate();
          return track_source(source, p);
        },
        // The defaults are the library's one tracker default (pipeline/video_tracker.hpp).
        "source"_a, "flow_preset"_a = std::string(flow::to_string(tracking_default.flow_preset)),
        "stride_px"_a = tracking_default.sampling.stride_px, "min_eigen_quality"_a = tracking_default.sampling.min_eigen_quality,
        "length"_a = tracking_default.pruning.length, "min_length"_a = tracking_default.pruning.min_length,
        "min_spread_m"_a = tracking_default.pruning.min_spread_m, "max_step_m"_a = tracking_default.pruning.max_step_m,
        "max_fb_error_m"_a = tracking_default.pruning.max_fb_error_m, "warm_start"_a = tracking_default.warm_start,
        "noise_aware"_a = tracking_default.noise_aware.has_value(), "calibrate_noise"_a = tracking_default.calibrate_noise,
        "static_camera"_a = tracking_default.static_camera.has_value(), "seed_test"_a = tracking_default.seed_test.has_value(),
        "max_width"_a = tracking_default.max_width,
        "Dense 3D+t trajectories of a Sequence or an iterable of Frames (scene flow of flow_preset between "
        "consecutive frames, Wang-style dense tracker on a stride_px grid, tracks of `length` steps; "
        "docs/trajectories.md).  warm_start: start each solve from the previous flow; noise_aware: the Kinect "
        "noise-relative static test in place of min_spread_m (calibrated on frames 0 and 1 with calibrate_noise); "
        "static_camera: solve only where the frames change (a fixed camera); seed_test (with static_camera): a track is "
        "also static when its first pixel sees the same surface throughout; max_width: wider frames are tracked shrunk "
        "by the smallest integer factor that fits (0: at their own size; pixel settings apply to the shrunk frames, the "
        "trajectories keep the input's pixels).  Returns a list of Trajectory.  "
        "The defaults are every kintraj program's: flow_preset='fast', min_spread_m=0.03, noise_aware=True.");
}

}  // namespace
}  // namespace kintraj::python

PYBIND11_MODULE(_kintraj, m) {
  namespace kp = kintraj::python;
  namespace py = pybind11;
  m.doc() = "kintraj: RGB-D scene flow, dense 3D+t trajectories, kinematic descriptors, bag-of-words gesture classifier";

  // kintraj.FileError: an OSError whose message is the library's ("<path>: <problem>") and whose
  // `path` is the file.  Not `filename`: OSError.__str__ would then print "[Errno None] ...".
  static PyObject* file_error_type = nullptr;
  file_error_type = py::exception<kintraj::file_error>(m, "FileError", PyExc_OSError).ptr();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const kintraj::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const kintraj::file_error& e) {
      py::object err = py::reinterpret_borrow<py::object>(file_error_type)(e.what());
      err.attr("path") = py::str(e.path().string());
      PyErr_SetObject(file_error_type, err.ptr());
    } catch (const kintraj::error& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    } catch (const cv::Exception& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });

  kp::bind_core(m);
  kp::bind_learn(m);
  kp::bind_extraction(m);
}
