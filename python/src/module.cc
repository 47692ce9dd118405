// The extension module twoview._twoview; the package twoview/__init__.py re-exports it.
#include "bindings.h"

PYBIND11_MODULE(_twoview, m) {
  namespace tp = twoview::python;
  m.doc() = "twoview: two-view structure from motion (C++ library bindings).";
  // Order matters: tables before the functions whose docstrings list them, the record and
  // the camera/pose classes before functions that return them.
  tp::RegisterRecord(m);
  tp::RegisterOptions(m);
  tp::RegisterCameras(m);
  tp::RegisterResults(m);
  tp::RegisterEstimators(m);
  tp::RegisterSolvers(m);
  tp::RegisterFlows(m);
  tp::RegisterMasks(m);
  tp::RegisterDepth(m);
  tp::RegisterPipeline(m);
  tp::RegisterMetrics(m);
  tp::RegisterExperiments(m);
}
