// The picture of a flow that `twoview flow` writes and Python's twoview.viz.flow_to_color
// returns: the Middlebury colour coding of the flow with a colour-wheel legend and the
// saturation magnitude written in the top-left corner.
#pragma once

#include <opencv2/core.hpp>

namespace twoview {

// The magnitude that saturates the colours: max_flow when positive, else the largest finite
// flow magnitude (1 when there is none), as FlowToColor picks it.
double FlowSaturation(const cv::Mat& flow, double max_flow);

// FlowToColor(flow, saturation) with the legend: a wheel whose rim is `saturation` px of flow
// in each direction, and the text "max N px".
cv::Mat FlowPictureWithLegend(const cv::Mat& flow, double saturation);

}  // namespace twoview
