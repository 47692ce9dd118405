// The extension module twoview._twoview; the package twoview/__init__.py re-exports it.
#include <opencv2/core.hpp>

#include "bindings.h"
#include "geometry/util/simd_target.h"

PYBIND11_MODULE(_twoview, m) {
  namespace tp = twoview::python;
  m.doc() = "twoview: two-view structure from motion (C++ library bindings).";
  // std::invalid_argument (the library's bad input) becomes ValueError by pybind11's default;
  // OpenCV's own checks (an image too small for DIS, ...) are input errors too.
  pybind11::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const cv::Exception& e) {
      PyErr_SetString(PyExc_ValueError,
                      ("OpenCV rejected the input: " + e.err + " (" + e.func + ")").c_str());
    }
  });
  // Order matters: tables before the functions whose docstrings list them, the record and
  // the camera/pose classes before functions that return them.
  tp::RegisterRecord(m);
  tp::RegisterOptions(m);
  tp::RegisterCameras(m);
  tp::RegisterResults(m);
  tp::RegisterEstimators(m);
  tp::RegisterModelFits(m);
  tp::RegisterSolvers(m);
  tp::RegisterPythonSolvers(m);
  tp::RegisterFlows(m);
  tp::RegisterMasks(m);
  tp::RegisterDepth(m);
  tp::RegisterPipeline(m);
  tp::RegisterMetrics(m);
  tp::RegisterExperiments(m);
  tp::RegisterReports(m);
  tp::RegisterViz(m);
  tp::RegisterRecordKinds(m);  // after every Register* declared its record kinds
  m.def("simd_targets", &twoview::SimdTargets,
        "simd_targets() -> list of the SIMD instruction sets the kernels can use here, best first");
  m.def("active_simd_target", &twoview::ActiveSimdTarget,
        "active_simd_target() -> the instruction set the SIMD kernels use now");
  m.def("use_simd_target", &twoview::UseSimdTarget, pybind11::arg("name"),
        "use_simd_target(name): the best instruction set the SIMD kernels may use, one of\n"
        "simd_targets() (e.g. 'AVX2', to measure what a CPU without AVX-512 runs), or 'best'.\n"
        "Process-wide. The geometry kernels give the same results on every target.");
}
