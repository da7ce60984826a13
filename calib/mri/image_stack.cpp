#include "calib/mri/image_stack.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/format.hpp"

namespace bodytwin::mri {
namespace {

std::string lower_ext(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

void append_slice(const cv::Mat& img, const std::string& where, LabelVolume& vol, std::vector<std::int32_t>& out) {
  if (img.empty()) throw ParseError(where, "OpenCV cannot decode this image; use PNG or TIFF label images");
  if (img.channels() != 1)
    throw ParseError(where,
                     "has " + std::to_string(img.channels()) + " channels; label images must be single-channel (grey)");
  if (vol.dim[0] == 0) {
    vol.dim[0] = img.cols;
    vol.dim[1] = img.rows;
  } else if (img.cols != vol.dim[0] || img.rows != vol.dim[1]) {
    throw ParseError(where, "is " + std::to_string(img.cols) + "x" + std::to_string(img.rows) +
                                " but the first slice is " + std::to_string(vol.dim[0]) + "x" +
                                std::to_string(vol.dim[1]) + "; all slices must match");
  }
  cv::Mat d;
  img.convertTo(d, CV_64F);
  for (int r = 0; r < d.rows; ++r) {
    const double* row = d.ptr<double>(r);
    for (int c = 0; c < d.cols; ++c) {
      if (row[c] != std::floor(row[c]) || std::abs(row[c]) > 2147483647.0)
        throw ParseError(where, "pixel (" + std::to_string(c) + ", " + std::to_string(r) +
                                    ") = " + std::to_string(row[c]) + " is not a whole-number label");
      out.push_back(static_cast<std::int32_t>(row[c]));
    }
  }
}

}  // namespace

LabelVolume read_label_stack(const std::vector<std::string>& files, const Eigen::Vector3d& spacing, SliceOrder order) {
  if (files.empty()) throw InputError("label image stack: no image files given");
  if (!(spacing.minCoeff() > 0) || !spacing.allFinite())
    throw InputError("label image stack: the voxel spacing must be positive (got " + format_number(spacing.x()) + ", " +
                     format_number(spacing.y()) + ", " + format_number(spacing.z()) + " m)");
  LabelVolume vol;
  vol.source = files.size() == 1 ? files[0] : std::filesystem::path(files[0]).parent_path().string();
  std::vector<std::vector<std::int32_t>> slices;
  for (const auto& f : files) {
    if (!std::filesystem::is_regular_file(f)) throw InputError(f + ": cannot open (no such file)");
    const std::string ext = lower_ext(f);
    std::vector<cv::Mat> pages;
    if (files.size() == 1 && (ext == ".tif" || ext == ".tiff")) {
      if (!cv::imreadmulti(f, pages, cv::IMREAD_UNCHANGED)) pages.clear();
    } else {
      pages.push_back(cv::imread(f, cv::IMREAD_UNCHANGED));
    }
    if (pages.empty()) throw ParseError(f, "OpenCV cannot decode this image; use PNG or TIFF label images");
    for (std::size_t p = 0; p < pages.size(); ++p) {
      slices.emplace_back();
      append_slice(pages[p], pages.size() > 1 ? f + ": page " + std::to_string(p) : f, vol, slices.back());
    }
  }
  vol.dim[2] = static_cast<int>(slices.size());
  if (order == SliceOrder::Descending) std::reverse(slices.begin(), slices.end());
  vol.labels.reserve(vol.size());
  for (const auto& s : slices) vol.labels.insert(vol.labels.end(), s.begin(), s.end());
  vol.index_to_scanner = Eigen::Matrix4d::Identity();
  vol.index_to_scanner.topLeftCorner<3, 3>() = spacing.asDiagonal();
  return vol;
}

std::vector<std::string> list_label_images(const std::string& directory) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(directory, ec)) {
    const std::string ext = lower_ext(e.path().string());
    if (e.is_regular_file() && (ext == ".png" || ext == ".tif" || ext == ".tiff")) files.push_back(e.path().string());
  }
  if (ec) throw InputError(directory + ": cannot list the directory (" + ec.message() + ")");
  if (files.empty()) throw InputError(directory + ": no .png, .tif or .tiff label images in this directory");
  std::sort(files.begin(), files.end());
  return files;
}

void write_label_slice(const LabelVolume& vol, int k, const std::string& path) {
  if (k < 0 || k >= vol.dim[2]) throw InputError(path + ": slice " + std::to_string(k) + " is outside the volume");
  cv::Mat img(vol.dim[1], vol.dim[0], CV_16U);
  for (int r = 0; r < vol.dim[1]; ++r)
    for (int c = 0; c < vol.dim[0]; ++c) {
      const std::int32_t l = vol.labels[vol.index(c, r, k)];
      if (l < 0 || l > 65535) throw InputError(path + ": label " + std::to_string(l) + " does not fit a 16-bit image");
      img.at<std::uint16_t>(r, c) = static_cast<std::uint16_t>(l);
    }
  std::vector<unsigned char> buf;
  if (!cv::imencode(lower_ext(path), img, buf))
    throw InputError(path + ": OpenCV cannot encode this image type; use .png or .tif");
  write_file_atomic(path, std::string(buf.begin(), buf.end()));
}

}  // namespace bodytwin::mri
