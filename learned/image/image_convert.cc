#include "learned/image/image_convert.h"

#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace twoview {

cv::Mat ToGray8(const cv::Mat& image) {
  if (image.depth() != CV_8U) throw std::invalid_argument("image: expected an 8-bit image");
  if (image.channels() == 1) return image;
  cv::Mat gray;
  cv::cvtColor(image, gray, image.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  return gray;
}

cv::Mat ToBgr8(const cv::Mat& image) {
  if (image.depth() != CV_8U) throw std::invalid_argument("image: expected an 8-bit image");
  if (image.channels() == 3) return image;
  cv::Mat bgr;
  cv::cvtColor(image, bgr, image.channels() == 4 ? cv::COLOR_BGRA2BGR : cv::COLOR_GRAY2BGR);
  return bgr;
}

cv::Mat ToGrayFloat(const cv::Mat& image) {
  cv::Mat gray, out;
  if (image.channels() == 3)
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 4)
    cv::cvtColor(image, gray, cv::COLOR_BGRA2GRAY);
  else
    gray = image;
  gray.convertTo(out, CV_32F);
  return out;
}

}  // namespace twoview
