// Flows and sparse matches: every FlowMatchers() / SparseMatchers() entry on numpy images,
// a reusable twoview.FlowMatcher, and the flow file readers and writers (learned/flow/flow_io.h).
#include <memory>
#include <mutex>

#include "bindings.h"
#include "experiments/io/match_records.h"
#include "experiments/pipelines/pose_pipeline.h"
#include "learned/flow/flow_io.h"
#include "learned/flow/flow_matcher.h"
#include "learned/sparse/sparse_matcher.h"
#include "options.h"

namespace twoview::python {

namespace {

const RecordKind& FlowKind() {
  static const RecordKind& kind =
      DeclareRecordKind(RecordKind("Flow", "flow.json")
                            .Extras({"flow", "confidence"})
                            .Aliases({{"name", "matcher"}, {"parameters", "matcher_parameters"}}));
  return kind;
}

}  // namespace

// A flow as its record (FlowResultToJson: what `twoview flow` says of the matcher and size)
// with the flow H x W x 2 float32 (NaN = unknown) and confidence H x W float32 or None.
py::object FlowRecord(const FlowField& f, const std::string& name, const std::string& parameters) {
  py::dict d;
  d["flow"] = ToNumpy(f.flow);
  d["confidence"] = ToNumpy(f.confidence);
  return MakeRecord(FlowKind(), FlowResultToJson(name, parameters, f.flow.cols, f.flow.rows), d);
}

FlowField FlowArg(const py::handle& flow, const py::handle& confidence, const std::string& name,
                  std::vector<py::object>* keep, const std::string& confidence_name) {
  FlowField f;
  HeldMat m = FlowValues(flow, name);
  f.flow = m.mat;
  keep->push_back(m.owner);
  if (!confidence.is_none()) {
    HeldMat c = FiniteMap(confidence, confidence_name, f.flow.size(), name);
    f.confidence = c.mat;
    keep->push_back(c.owner);
  }
  return f;
}

namespace {

// A matcher made once from its spec (models load once), used from any thread in turn.
struct PyFlowMatcher {
  std::shared_ptr<FlowMatcher> matcher;
  std::string spec;
  std::shared_ptr<std::mutex> mutex = std::make_shared<std::mutex>();
};

PyFlowMatcher MakeMatcher(const std::string& spec, const py::kwargs& params) {
  const std::string full = SpecWithParams(spec, params, "matcher");
  return {std::shared_ptr<FlowMatcher>(MakeFlowMatcher(full)), full};
}

void CheckPair(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size())
    ThrowValue("image1: size " + std::to_string(b.cols) + "x" + std::to_string(b.rows) +
               " differs from image0 (" + std::to_string(a.cols) + "x" + std::to_string(a.rows) +
               ")");
}

py::object Compute(PyFlowMatcher& m, const py::object& image0, const py::object& image1,
                   bool backward) {
  const HeldMat a = Image8(image0, "image0"), b = Image8(image1, "image1");
  CheckPair(a.mat, b.mat);
  FlowField f;
  {
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(*m.mutex);
    f = backward ? m.matcher->ComputeBackward(a.mat, b.mat) : m.matcher->Compute(a.mat, b.mat);
  }
  return FlowRecord(f, m.matcher->Name(), m.matcher->Parameters());
}

py::object SparseMatch(const py::object& image0, const py::object& image1, const std::string& spec,
                       const py::kwargs& params) {
  const std::unique_ptr<SparseMatcher> m =
      MakeSparseMatcher(SpecWithParams(spec, params, "matcher"));
  const HeldMat a = Image8(image0, "image0"), b = Image8(image1, "image1");
  Correspondences c;
  std::map<std::string, double> counts;
  {
    py::gil_scoped_release release;
    c = m->Match(a.mat, b.mat, &counts);
  }
  py::dict d;
  d["x0"] = ToArray(c.x0);
  d["x1"] = ToArray(c.x1);
  d["confidence"] = ToArray(c.confidence);
  d["counts"] = ToDict(counts);
  d["name"] = m->Name();
  d["parameters"] = m->Parameters();
  return MakeRecord("SparseMatches", d);
}

template <class Registry>
py::list EntryList(const Registry& r, const std::string& kind) {
  py::list out;
  for (const auto& e : r.entries()) {
    py::dict d;
    d["name"] = e.name;
    d["help"] = e.help;
    d["type"] = kind;
    if constexpr (std::is_same_v<std::decay_t<decltype(e)>, FlowMatcherEntry>)
      d["takes_path"] = e.takes_path;
    out.append(MakeRecord("Matcher", d));
  }
  return out;
}

}  // namespace

void RegisterFlows(py::module_& m) {
  FlowKind();
  // The pipeline's matcher is the default (PosePipelineOptions: matcher).
  const py::object matcher = OptionDefault(PosePipelineOptions::Table(), "matcher");
  static const std::string compute_doc =
      "compute_flow(image0, image1, matcher=" + std::string(py::repr(matcher)) +
      ", *, backward=False, **params) -> Record\n\n"
      "Dense flow of any FlowMatchers() entry on uint8 gray/BGR (or float [0, 1]) images: flow H "
      "x W x 2\n"
      "float32 (pixel (x, y) of image 0 moves to (x + u, y + v)), confidence H x W or None; and "
      "the keys\n"
      "of `twoview flow`'s result: matcher, matcher_parameters, method, width, height.";
  m.def(
      "matchers",
      [] {
        py::list out = EntryList(FlowMatchers(), "flow");
        for (const auto& e : EntryList(SparseMatchers(), "sparse")) out.append(e);
        return out;
      },
      "The registered matchers: dense flow (type 'flow': compute_flow, FlowMatcher) and sparse "
      "('sparse':\n"
      "sparse_match); records with name, help, type. Any of them is a `matcher` of pose().");
  py::class_<PyFlowMatcher>(
      m, "FlowMatcher",
      "A dense flow matcher made once from its spec (FlowMatchers(): 'dis', 'deepflow',\n"
      "'file:PATH', ...); keyword parameters are the component's own (preset='fast').")
      .def(py::init(&MakeMatcher), py::arg("spec") = matcher)
      .def(
          "compute",
          [](PyFlowMatcher& m, const py::object& a, const py::object& b) {
            return Compute(m, a, b, false);
          },
          py::arg("image0"), py::arg("image1"),
          "Flow image0 -> image1: Record(flow H x W x 2 float32 (NaN = unknown), confidence or "
          "None,\n"
          "matcher, matcher_parameters, method, width, height).")
      .def(
          "compute_backward",
          [](PyFlowMatcher& m, const py::object& a, const py::object& b) {
            return Compute(m, a, b, true);
          },
          py::arg("image0"), py::arg("image1"),
          "Flow image1 -> image0 (for a forward-backward check).")
      .def_property_readonly("name", [](const PyFlowMatcher& m) { return m.matcher->Name(); })
      .def_property_readonly("parameters",
                             [](const PyFlowMatcher& m) { return m.matcher->Parameters(); })
      .def_property_readonly("spec", [](const PyFlowMatcher& m) { return m.spec; })
      .def("__repr__", [](const PyFlowMatcher& m) { return "FlowMatcher('" + m.spec + "')"; });
  m.def(
      "compute_flow",
      [](const py::object& image0, const py::object& image1, const std::string& matcher,
         bool backward, const py::kwargs& params) {
        PyFlowMatcher fm = MakeMatcher(matcher, params);
        return Compute(fm, image0, image1, backward);
      },
      py::arg("image0"), py::arg("image1"), py::arg("matcher") = matcher, py::kw_only(),
      py::arg("backward") = false, compute_doc.c_str());
  m.def("sparse_match", &SparseMatch, py::arg("image0"), py::arg("image1"),
        py::arg("matcher") = "sift",
        "sparse_match(image0, image1, matcher='sift', **params) -> Record(x0, x1, confidence, "
        "counts)\n\n"
        "Sparse feature matches of any SparseMatchers() entry (sift, orb, ...).");

  m.def(
      "read_flow",
      [](const py::object& path) { return ToNumpy(ReadFlowFile(PathArg(path, "path"))); },
      py::arg("path"),
      "A flow file (.flo, .pfm, .png KITTI 16-bit, .npy) as H x W x 2 float32, NaN = unknown.");
  m.def(
      "write_flow",
      [](const py::object& path, const py::object& flow) {
        const HeldMat f = FloatMap(flow, "flow", 2);  // non-finite values: unknown in the file
        WriteFlowFile(PathArg(path, "path"), f.mat);
      },
      py::arg("path"), py::arg("flow"),
      "Writes an H x W x 2 flow; the format follows the extension.");
  m.def(
      "read_confidence",
      [](const py::object& path) { return ToNumpy(ReadConfidenceFile(PathArg(path, "path"))); },
      py::arg("path"), "A one-channel map (.pfm, .npy) as H x W float32.");
  m.def(
      "write_confidence",
      [](const py::object& path, const py::object& conf) {
        const HeldMat c = FloatMap(conf, "confidence", 1);
        WriteConfidenceFile(PathArg(path, "path"), c.mat);
      },
      py::arg("path"), py::arg("confidence"), "Writes an H x W map (.pfm, .npy).");
  m.def(
      "read_flow_with_confidence",
      [](const py::object& path) {
        const std::string p = PathArg(path, "path");
        return FlowRecord(ReadFlowWithConfidence(p), "file", p);
      },
      py::arg("path"),
      "A flow file and the confidence beside it (STEM.conf.pfm / .npy) when present.");
}

}  // namespace twoview::python
