#include "learned/image/resize.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace twoview {

double DownsampleToMaxSize(int max_size, cv::Mat* image0, cv::Mat* image1, Camera* camera0,
                           Camera* camera1) {
  double scale = 1.0;
  const int longer = std::max(image0->cols, image0->rows);
  if (max_size > 0 && longer > max_size) {
    const double s = static_cast<double>(max_size) / longer;
    const cv::Size size(static_cast<int>(std::lround(image0->cols * s)),
                        static_cast<int>(std::lround(image0->rows * s)));
    scale = static_cast<double>(size.width) / image0->cols;
    cv::Mat small0, small1;
    cv::resize(*image0, small0, size, 0, 0, cv::INTER_AREA);
    cv::resize(*image1, small1, size, 0, 0, cv::INTER_AREA);
    *image0 = small0;
    *image1 = small1;
    *camera0 = camera0->Scaled(scale);
    *camera1 = camera1->Scaled(scale);
  }
  camera0->width = camera1->width = image0->cols;
  camera0->height = camera1->height = image0->rows;
  return scale;
}

}  // namespace twoview
