#include "learned/image/undistort.h"

#include <cmath>
#include <list>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>

namespace twoview {
namespace {

const char* kWhat = "undistortion camera";

void CheckSize(const Camera& camera, cv::Size size) {
  if (size.width <= 0 || size.height <= 0) {
    throw std::invalid_argument("UndistortImage: empty image");
  }
  if ((camera.width != 0 && camera.width != size.width) ||
      (camera.height != 0 && camera.height != size.height)) {
    throw std::invalid_argument(
        std::string(kWhat) + ": the image is " + std::to_string(size.width) + "x" +
        std::to_string(size.height) + " but the camera's size is " + std::to_string(camera.width) +
        "x" + std::to_string(camera.height) + " (resize the camera with Camera::Scaled)");
  }
}

// Marks the pixels where the map reverses orientation (past the lens model's fold): their
// source pixel belongs to another ray. Central differences inside, one-sided at the borders.
void DropFoldedPixels(cv::Mat* mx, cv::Mat* my) {
  const int w = mx->cols, h = mx->rows;
  cv::Mat bad(mx->size(), CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < h; ++y) {
    const int y0 = std::max(y - 1, 0), y1 = std::min(y + 1, h - 1);
    for (int x = 0; x < w; ++x) {
      const int x0 = std::max(x - 1, 0), x1 = std::min(x + 1, w - 1);
      const double ax = mx->at<float>(y, x1) - mx->at<float>(y, x0);
      const double ay = my->at<float>(y, x1) - my->at<float>(y, x0);
      const double bx = mx->at<float>(y1, x) - mx->at<float>(y0, x);
      const double by = my->at<float>(y1, x) - my->at<float>(y0, x);
      const double det = ax * by - ay * bx;
      // A 1-pixel-wide image has no differences along that axis; trust it.
      if ((w > 1 && h > 1) && !(det > 0)) bad.at<uchar>(y, x) = 1;
    }
  }
  mx->setTo(-1.0f, bad);
  my->setTo(-1.0f, bad);
}

}  // namespace

UndistortMaps MakeUndistortMaps(const Camera& camera, cv::Size size) {
  camera.Validate(kWhat);
  CheckSize(camera, size);
  const Camera pinhole = camera.Undistorted();
  UndistortMaps maps;
  maps.map_x.create(size, CV_32FC1);
  maps.map_y.create(size, CV_32FC1);
  cv::parallel_for_(cv::Range(0, size.height), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      float* mx = maps.map_x.ptr<float>(y);
      float* my = maps.map_y.ptr<float>(y);
      for (int x = 0; x < size.width; ++x) {
        const Eigen::Vector2d xn = pinhole.PixelToNormalized({x, y});
        const Eigen::Vector2d p = camera.NormalizedToPixel(xn);
        // Far past a fold the lens model mirrors rays through the centre: no pixel there.
        const Eigen::Vector2d xd((p.x() - camera.cx) / camera.fx, (p.y() - camera.cy) / camera.fy);
        const bool ok = p.allFinite() && xn.dot(xd) >= 0;
        mx[x] = ok ? static_cast<float>(p.x()) : -1.0f;
        my[x] = ok ? static_cast<float>(p.y()) : -1.0f;
      }
    }
  });
  DropFoldedPixels(&maps.map_x, &maps.map_y);
  return maps;
}

std::shared_ptr<const UndistortMaps> CachedUndistortMaps(const Camera& camera, cv::Size size) {
  constexpr size_t kCapacity = 8;
  static std::mutex mutex;
  static std::list<std::pair<std::string, std::shared_ptr<const UndistortMaps>>> cache;
  camera.Validate(kWhat);
  // ToColmapLine writes every parameter exactly (shortest round-trip digits): a faithful key.
  const std::string key =
      camera.ToColmapLine() + " @" + std::to_string(size.width) + "x" + std::to_string(size.height);
  {
    std::lock_guard<std::mutex> lock(mutex);
    for (auto it = cache.begin(); it != cache.end(); ++it) {
      if (it->first == key) {
        cache.splice(cache.begin(), cache, it);  // most recently used first
        return cache.front().second;
      }
    }
  }
  // Computed outside the lock; two threads asking at once may both compute it, harmlessly.
  auto maps = std::make_shared<const UndistortMaps>(MakeUndistortMaps(camera, size));
  std::lock_guard<std::mutex> lock(mutex);
  cache.emplace_front(key, maps);
  if (cache.size() > kCapacity) cache.pop_back();
  return maps;
}

cv::Mat UndistortImage(const cv::Mat& image, const Camera& camera, int interpolation) {
  if (image.empty()) throw std::invalid_argument("UndistortImage: empty image");
  camera.Validate(kWhat);
  CheckSize(camera, image.size());
  if (!camera.HasDistortion()) return image;
  const std::shared_ptr<const UndistortMaps> maps = CachedUndistortMaps(camera, image.size());
  cv::Mat out;
  cv::remap(image, out, maps->map_x, maps->map_y, interpolation, cv::BORDER_CONSTANT,
            cv::Scalar::all(0));
  return out;
}

}  // namespace twoview
