#include "learned/matching/thread_budget.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include <opencv2/core/utility.hpp>

namespace twoview {

int CurrentThreadBudget() { return std::max(1, cv::getNumThreads()); }

ScopedThreadBudget::ScopedThreadBudget(int threads) {
  if (threads < 0)
    throw std::invalid_argument("threads: must be >= 0, got " + std::to_string(threads));
  if (threads > 0 && threads != cv::getNumThreads()) {
    previous_ = cv::getNumThreads();
    cv::setNumThreads(threads);
  }
  threads_ = CurrentThreadBudget();
}

ScopedThreadBudget::~ScopedThreadBudget() {
  if (previous_ >= 0) cv::setNumThreads(previous_);
}

}  // namespace twoview
