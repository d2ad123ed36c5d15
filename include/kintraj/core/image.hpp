#ifndef KINTRAJ_CORE_IMAGE_HPP
#define KINTRAJ_CORE_IMAGE_HPP

/// \file
/// `image<T>`: a row-major 2-D plane of `T`, owning its pixels or viewing someone
/// else's, with bounds-aware bilinear sampling.

#include <cmath>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "kintraj/core/error.hpp"

namespace kintraj {

/// A row-major plane of `width x height` pixels of type `T`.
///
/// Value semantics when owning: copying an owning image copies its pixels, so two
/// owning images never alias.  A view (`image::view`) refers to memory it does not
/// own; copying a view copies the reference.  The viewed memory must outlive the
/// view.  `stride()` is in elements, `stride() >= width()`.
/// Invariant: `width() >= 0`, `height() >= 0`, `data()` valid for
/// `(height()-1) * stride() + width()` elements when not empty.
template <class T>
class image {
 public:
  using value_type = T;

  image() = default;
  /// An owning image filled with `fill`.  Throws `invalid_argument` on negative sizes.
  image(int width, int height, const T& fill = T{}) : width_(width), height_(height), stride_(width) {
    if (width < 0 || height < 0)
      throw invalid_argument("image: negative size " + std::to_string(width) + "x" + std::to_string(height));
    storage_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), fill);
    data_ = storage_.data();
  }

  /// A non-owning view of `data` with `stride` elements between rows.
  static image view(T* data, int width, int height, std::ptrdiff_t stride) {
    if (width < 0 || height < 0 || stride < width)
      throw invalid_argument("image::view: bad geometry");
    image v;
    v.width_ = width;
    v.height_ = height;
    v.stride_ = stride;
    v.data_ = data;
    return v;
  }

  image(const image& o) { copy_from(o); }
  image& operator=(const image& o) {
    if (this != &o) copy_from(o);
    return *this;
  }
  image(image&& o) noexcept { move_from(std::move(o)); }
  image& operator=(image&& o) noexcept {
    if (this != &o) move_from(std::move(o));
    return *this;
  }

  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }
  std::ptrdiff_t stride() const noexcept { return stride_; }
  std::size_t size() const noexcept { return static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_); }
  bool empty() const noexcept { return width_ == 0 || height_ == 0; }
  bool owns() const noexcept { return !storage_.empty() || data_ == nullptr; }
  /// True where the image is stored without row padding (so `pixels()` is valid).
  bool contiguous() const noexcept { return stride_ == width_; }

  T* data() noexcept { return data_; }
  const T* data() const noexcept { return data_; }
  T* row(int y) noexcept { return data_ + static_cast<std::ptrdiff_t>(y) * stride_; }
  const T* row(int y) const noexcept { return data_ + static_cast<std::ptrdiff_t>(y) * stride_; }

  /// Unchecked access; precondition `contains(x, y)`.
  T& operator()(int x, int y) noexcept { return row(y)[x]; }
  const T& operator()(int x, int y) const noexcept { return row(y)[x]; }

  /// Checked access: throws `invalid_argument` outside the image.
  T& at(int x, int y) {
    check(x, y);
    return (*this)(x, y);
  }
  const T& at(int x, int y) const {
    check(x, y);
    return (*this)(x, y);
  }

  bool contains(int x, int y) const noexcept { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  template <class U>
  bool same_size(const image<U>& o) const noexcept { return width_ == o.width() && height_ == o.height(); }

  /// All pixels as one span; precondition `contiguous()`.
  std::span<T> pixels() noexcept { return {data_, size()}; }
  std::span<const T> pixels() const noexcept { return {data_, size()}; }

  /// Makes this an owning `width x height` image (stride = width) that keeps its storage
  /// when the storage holds enough pixels and grows it otherwise; it never shrinks, so a
  /// buffer reshaped across pyramid levels allocates once.  Pixel values afterwards are
  /// unspecified (old contents or `T{}`): for buffers that are written before they are
  /// read.  A view becomes an owning image.  Throws `invalid_argument` on negative sizes.
  void reshape(int width, int height) {
    if (width < 0 || height < 0)
      throw invalid_argument("image::reshape: negative size " + std::to_string(width) + "x" + std::to_string(height));
    const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    if (storage_.size() < n) storage_.resize(n);
    width_ = width;
    height_ = height;
    stride_ = width;
    data_ = storage_.empty() ? nullptr : storage_.data();
  }

  void fill(const T& v) {
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x) (*this)(x, y) = v;
  }

 private:
  void check(int x, int y) const {
    if (!contains(x, y))
      throw invalid_argument("image::at: (" + std::to_string(x) + ", " + std::to_string(y) + ") outside " +
                             std::to_string(width_) + "x" + std::to_string(height_));
  }
  void copy_from(const image& o) {
    width_ = o.width_;
    height_ = o.height_;
    if (o.storage_.empty() && o.data_ != nullptr) {  // a view stays a view
      storage_.clear();
      stride_ = o.stride_;
      data_ = o.data_;
      return;
    }
    stride_ = width_;
    storage_.resize(o.size());
    data_ = storage_.empty() ? nullptr : storage_.data();
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x) storage_[static_cast<std::size_t>(y) * width_ + x] = o(x, y);
  }
  void move_from(image&& o) noexcept {
    const bool was_view = o.storage_.empty();
    width_ = o.width_;
    height_ = o.height_;
    stride_ = o.stride_;
    storage_ = std::move(o.storage_);
    data_ = was_view ? o.data_ : storage_.data();
    o.width_ = o.height_ = 0;
    o.stride_ = 0;
    o.data_ = nullptr;
    o.storage_.clear();
  }

  int width_ = 0;
  int height_ = 0;
  std::ptrdiff_t stride_ = 0;
  std::vector<T> storage_;
  T* data_ = nullptr;
};

/// A deep, owning copy of any image (views included).
template <class T>
image<T> clone(const image<T>& src) {
  image<T> out(src.width(), src.height());
  for (int y = 0; y < src.height(); ++y)
    for (int x = 0; x < src.width(); ++x) out(x, y) = src(x, y);
  return out;
}

/// Bilinear sample of a scalar plane at the continuous position (x, y), with
/// pixel centres at integer coordinates.
///
/// Returns `std::nullopt` when (x, y) is outside `[0, w-1] x [0, h-1]` (or not
/// finite): it never reads outside the plane.  NaN pixels propagate (a
/// neighbour with weight > 0 that is NaN makes the result NaN), so NaN-as-missing
/// depth stays missing.
template <class T>
  requires std::is_arithmetic_v<T>
std::optional<double> sample_bilinear(const image<T>& img, double x, double y) noexcept {
  if (!(x >= 0.0 && y >= 0.0 && x <= img.width() - 1.0 && y <= img.height() - 1.0)) return std::nullopt;
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const int x1 = x0 + 1 < img.width() ? x0 + 1 : x0;
  const int y1 = y0 + 1 < img.height() ? y0 + 1 : y0;
  const double ax = x - x0, ay = y - y0;
  auto w = [](double a, double v) { return a == 0.0 ? 0.0 : a * v; };  // 0 * NaN stays out
  const double top = w(1 - ax, img(x0, y0)) + w(ax, img(x1, y0));
  const double bot = w(1 - ax, img(x0, y1)) + w(ax, img(x1, y1));
  return w(1 - ay, top) + w(ay, bot);
}

}  // namespace kintraj

#endif  // KINTRAJ_CORE_IMAGE_HPP
