// Masks: any MaskComponents() spec ("sift+fb", "dog+fb", "grid:stride=8+confidence", ...) on
// an image pair and a user's flow (a learned network's output as numpy arrays), giving the
// mask's record (experiments/io/match_records.h): the sampled matches and the kept-after counts.
#include <memory>

#include "bindings.h"
#include "experiments/io/match_records.h"
#include "experiments/pipelines/pose_pipeline.h"
#include "learned/flow/flow_matcher.h"
#include "learned/masks/match_mask.h"
#include "options.h"

namespace twoview::python {

namespace {

const RecordKind& Kind() {
  static const RecordKind& kind =
      DeclareRecordKind(RecordKind("MaskResult", "records.json#/$defs/MaskResult")
                            .Types({{"x0", FieldType::kPoints},
                                    {"x1", FieldType::kPoints},
                                    {"locations", FieldType::kPoints},
                                    {"score", FieldType::kVector},
                                    {"kept_after", FieldType::kPairs}}));
  return kind;
}

py::object ApplyMaskFn(const py::object& image0, const py::object& image1, const py::object& flow,
                       const std::string& mask, const py::object& confidence,
                       const py::object& backward, const py::object& matcher, uint64_t seed) {
  std::vector<py::object> keep;
  const MaskSpec spec = MaskSpec::Parse(mask);
  const FlowField fwd = FlowArg(flow, confidence, "flow", &keep);
  const HeldMat a = Image8(image0, "image0"), b = Image8(image1, "image1");
  if (a.mat.size() != fwd.flow.size() || b.mat.size() != fwd.flow.size())
    ThrowValue("flow: size " + std::to_string(fwd.flow.cols) + "x" + std::to_string(fwd.flow.rows) +
               " differs from the images' (" + std::to_string(a.mat.cols) + "x" +
               std::to_string(a.mat.rows) + ")");
  FlowField bwd;
  if (!backward.is_none()) {
    bwd = FlowArg(backward, py::none(), "backward", &keep);
    if (bwd.flow.size() != fwd.flow.size()) ThrowValue("backward: size differs from flow");
  }
  std::unique_ptr<FlowMatcher> m;
  if (!matcher.is_none()) {
    if (!py::isinstance<py::str>(matcher))
      ThrowType("matcher: expected a flow matcher spec (str) or None");
    m = MakeFlowMatcher(matcher.cast<std::string>());
  }
  MaskResult r;
  Correspondences c;
  {
    py::gil_scoped_release release;
    MaskContext ctx;
    ctx.image0 = &a.mat;
    ctx.image1 = &b.mat;
    ctx.matcher = m.get();
    ctx.seed = seed;
    ctx.backward = backward.is_none() ? nullptr : &bwd;
    r = ApplyMask(spec, fwd, ctx);
    c = SampleFlow(fwd, r);
  }
  return MakeRecord(Kind(), MaskResultToJson(r, c));
}

}  // namespace

void RegisterMasks(py::module_& m) {
  m.def(
      "masks",
      [] {
        py::list out;
        for (const MaskEntry& e : MaskComponents().entries()) {
          py::dict d;
          d["name"] = e.name;
          d["help"] = e.help;
          d["is_source"] = e.is_source;
          out.append(MakeRecord("MaskComponent", d));
        }
        return out;
      },
      "The registered mask components (sources pick locations, filters keep some): name, help,\n"
      "is_source. A mask spec chains them: 'sift+fb', 'dog:max=2000+fb:tau=0.5+border:px=8'.");
  // The pipeline's mask and seed are the defaults (PosePipelineOptions: mask, seed).
  const py::object mask = OptionDefault(PosePipelineOptions::Table(), "mask");
  const py::object seed = OptionDefault(PosePipelineOptions::Table(), "seed");
  static const std::string doc =
      "apply_mask(image0, image1, flow, mask=" + std::string(py::repr(mask)) +
      ", *, confidence=None, backward=None, matcher=None,\n"
      "           seed=" +
      std::string(py::repr(seed)) +
      ") -> Record\n\n"
      "Runs a mask spec on a forward flow (H x W x 2, image 0 -> 1; e.g. a network's output) and "
      "samples\n"
      "the flow at the kept locations: x0, x1 (N x 2 pixel matches), score (the flow's "
      "confidence, or\n"
      "1 / (1 + fb error), or empty), kept_after [(component, count), ...], num_candidates.\n"
      "The default mask is the pipeline's (pose(), `twoview pose`); 'sift+fb' is the paper's.\n"
      "The 'fb' filter needs the backward flow (image 1 -> 0): `backward`, or a `matcher` spec "
      "that\n"
      "computes it. `confidence` (H x W) feeds the 'confidence' filter and the scores.";
  Kind();
  m.def("apply_mask", &ApplyMaskFn, py::arg("image0"), py::arg("image1"), py::arg("flow"),
        py::arg("mask") = mask, py::kw_only(), py::arg("confidence") = py::none(),
        py::arg("backward") = py::none(), py::arg("matcher") = py::none(), py::arg("seed") = seed,
        doc.c_str());
}

}  // namespace twoview::python
