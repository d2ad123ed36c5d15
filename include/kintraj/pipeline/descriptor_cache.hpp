#ifndef KINTRAJ_PIPELINE_DESCRIPTOR_CACHE_HPP
#define KINTRAJ_PIPELINE_DESCRIPTOR_CACHE_HPP

/// \file
/// `descriptor_cache`: per-video descriptors on disk, keyed by input content +
/// parameters, so a re-run that changes only the codebook or the SVM skips the
/// kinematics.  Each entry carries its size and a checksum; a corrupt entry reads
/// as a miss (and is then overwritten).

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "kintraj/core/error.hpp"
#include "kintraj/detail/hash.hpp"
#include "kintraj/io/atomic_file.hpp"
#include "kintraj/learn/bow_classifier.hpp"

namespace kintraj::pipeline {

/// Entry layout (little-endian host order): "KTDC" magic, u32 version 1, u64
/// payload bytes, u64 FNV-1a of the payload, then the payload: u32 channels, per
/// channel u64 rows, u64 cols, rows*cols doubles (column-major).
class descriptor_cache {
 public:
  explicit descriptor_cache(std::filesystem::path dir) : dir_(std::move(dir)) {
    std::error_code ec;
    std::filesystem::create_directories(dir_, ec);
    if (!std::filesystem::is_directory(dir_)) throw file_error(dir_, "cannot create the cache folder");
  }

  /// The entry file of a key (the key's FNV-1a hash in hex).
  std::filesystem::path entry(const std::string& key) const {
    char b[32];
    std::snprintf(b, sizeof b, "%016llx.ktdc", static_cast<unsigned long long>(detail::fnv1a(key.data(), key.size())));
    return dir_ / b;
  }

  /// The cached descriptors, or nullopt on a miss or a corrupt entry.
  std::optional<learn::video_features> load(const std::string& key) const {
    std::ifstream in(entry(key), std::ios::binary);
    if (!in) return std::nullopt;
    char magic[4];
    std::uint32_t version = 0;
    std::uint64_t bytes = 0, sum = 0;
    in.read(magic, 4);
    in.read(reinterpret_cast<char*>(&version), 4);
    in.read(reinterpret_cast<char*>(&bytes), 8);
    in.read(reinterpret_cast<char*>(&sum), 8);
    if (!in || std::memcmp(magic, "KTDC", 4) != 0 || version != 1) return std::nullopt;
    // The header's size must match the file before anything is allocated (a truncated or
    // corrupt header must not ask for gigabytes).
    std::error_code ec;
    const std::uintmax_t file_bytes = std::filesystem::file_size(entry(key), ec);
    if (ec || file_bytes < 24 || bytes != file_bytes - 24) return std::nullopt;
    std::string payload(bytes, '\0');
    in.read(payload.data(), static_cast<std::streamsize>(bytes));
    if (static_cast<std::uint64_t>(in.gcount()) != bytes || in.peek() != std::char_traits<char>::eof()) return std::nullopt;
    if (detail::fnv1a(payload.data(), payload.size()) != sum) return std::nullopt;
    learn::video_features v;
    std::size_t at = 0;
    auto take = [&](void* dst, std::size_t n) {
      if (at + n > payload.size()) return false;
      if (n > 0) std::memcpy(dst, payload.data() + at, n);  // an empty matrix has data() == nullptr
      at += n;
      return true;
    };
    std::uint32_t nc = 0;
    if (!take(&nc, 4)) return std::nullopt;
    for (std::uint32_t c = 0; c < nc; ++c) {
      std::uint64_t r = 0, k = 0;
      if (!take(&r, 8) || !take(&k, 8)) return std::nullopt;
      if (r > payload.size() || k > payload.size() || (r != 0 && k > (payload.size() - at) / 8 / r)) return std::nullopt;
      Eigen::MatrixXd M(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(k));
      if (!take(M.data(), static_cast<std::size_t>(r * k * 8))) return std::nullopt;
      v.channels.push_back(std::move(M));
    }
    if (at != payload.size()) return std::nullopt;
    return v;
  }

  /// Stores descriptors under `key` (atomically).
  void store(const std::string& key, const learn::video_features& v) const {
    std::string payload;
    auto put = [&](const void* p, std::size_t n) {
      if (n > 0) payload.append(static_cast<const char*>(p), n);
    };
    const auto nc = static_cast<std::uint32_t>(v.channels.size());
    put(&nc, 4);
    for (const auto& M : v.channels) {
      const auto r = static_cast<std::uint64_t>(M.rows()), k = static_cast<std::uint64_t>(M.cols());
      put(&r, 8);
      put(&k, 8);
      put(M.data(), static_cast<std::size_t>(r * k * 8));
    }
    const std::uint64_t bytes = payload.size(), sum = detail::fnv1a(payload.data(), payload.size());
    const std::uint32_t version = 1;
    const auto path = entry(key);
    io::output_file out(path, io::standard_output::refused);
    out.write("KTDC", 4);
    out.write(&version, 4);
    out.write(&bytes, 8);
    out.write(&sum, 8);
    out.write(payload.data(), payload.size());
    out.commit();
  }


 private:
  std::filesystem::path dir_;
};

}  // namespace kintraj::pipeline

#endif  // KINTRAJ_PIPELINE_DESCRIPTOR_CACHE_HPP
