# Baselines on the same inputs as our pipeline: COLMAP (CLI + SQLite database), SIFT matching
# + five-point, OpenCV findEssentialMat.
twoview_library(twoview_baselines
  DIRS . colmap opencv sift
  LINK twoview_learned twoview_geometry ${OpenCV_LIBS}
  PRIVATE SQLite::SQLite3 nlohmann_json::nlohmann_json)
