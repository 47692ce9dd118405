// Read access to DeMoN's multi-view HDF5 files through the HDF5 C API, and the decoders of
// their payloads (WebP images, LZ4-compressed float16 depth). The layout is the one of
// lmb-freiburg/demon multivih5datareaderop/README.md ("HDF5 Data Format"):
//   /<group>/frames/t0/v<k>/image   1-D int8: WebP bytes, attribute format = "webp"
//   /<group>/frames/t0/v<k>/depth   1-D int8: LZ4 block of height*width float16, attributes
//                                   format = "lz4half", depth_metric = camera_z | ray_length,
//                                   extents = [height, width]
//   /<group>/frames/t0/v<k>/camera  17 float64: fx fy skew cx cy, R column-major, t
//                                   (world-to-camera, X_cam = R X + t); format = "pinhole"
//   /<group>/frames/t0              attribute viewpoint_pairs (int pairs, test files: [0 1])
// Groups whose name starts with '.' are reserved. Every error names the file and the object.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace twoview::datasets {

class H5File {
 public:
  explicit H5File(const std::string& path);  // throws when it is not a readable HDF5 file
  ~H5File();
  H5File(const H5File&) = delete;
  H5File& operator=(const H5File&) = delete;

  const std::string& path() const { return path_; }
  bool Exists(const std::string& object) const;  // a link of that path exists
  // Names of the groups directly under `group`, sorted.
  std::vector<std::string> Groups(const std::string& group) const;
  bool HasAttribute(const std::string& object, const std::string& name) const;
  std::string StringAttribute(const std::string& object, const std::string& name) const;
  std::vector<long long> IntAttribute(const std::string& object, const std::string& name) const;
  std::vector<unsigned char> ReadBytes(const std::string& dataset) const;  // 1-byte integers
  std::vector<double> ReadDoubles(const std::string& dataset) const;       // floats of any size

 private:
  [[noreturn]] void Fail(const std::string& object, const std::string& why) const;
  std::string path_;
  long long file_ = -1;  // hid_t
};

// WebP bytes -> BGR image (libwebp, decoded as DeMoN's reader does); throws naming `what`.
cv::Mat DecodeWebp(const std::vector<unsigned char>& bytes, const std::string& what);
// LZ4 block of width * height float16 values -> CV_32F; throws naming `what` when the block
// is corrupt or does not hold exactly that many values.
cv::Mat DecodeLz4HalfDepth(const std::vector<unsigned char>& bytes, int width, int height,
                           const std::string& what);

}  // namespace twoview::datasets
