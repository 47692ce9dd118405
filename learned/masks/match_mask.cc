#include "learned/masks/match_mask.h"

#include <sstream>
#include <stdexcept>

#include "learned/flow/flow_sampling.h"

namespace twoview {
namespace {

std::shared_ptr<const MaskComponent> Make(const SpecParams& c) {
  const MaskEntry* e = MaskComponents().Find(c.name);
  if (!e) throw std::invalid_argument(MaskComponents().Unknown(c.name));
  return e->make(c);
}

bool IsSource(const std::string& name) {
  const MaskEntry* e = MaskComponents().Find(name);
  return e && e->is_source;
}

std::string SourceNames() {
  std::string s;
  for (const MaskEntry& e : MaskComponents().entries())
    if (e.is_source) s += (s.empty() ? "" : ", ") + e.name;
  return s;
}

const MaskSpec& Parsed(const MaskSpec& spec, MaskSpec* storage) {
  if (!spec.stages.empty()) return spec;
  *storage = MaskSpec::Parse(spec.text);
  return *storage;
}

}  // namespace

MaskSpec MaskSpec::Parse(const std::string& text) {
  MaskSpec spec;
  spec.text = text;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, '+')) {
    spec.components.push_back(ParseSpecParams(part, "'" + text + "'"));
    spec.stages.push_back(Make(spec.components.back()));
  }
  if (spec.components.empty() || text.empty() || text.back() == '+') {
    throw std::invalid_argument("'" + text + "': empty mask spec or component");
  }
  for (size_t i = 1; i < spec.components.size(); ++i) {
    if (IsSource(spec.components[i].name)) {
      throw std::invalid_argument("'" + text + "': '" + spec.components[i].name +
                                  "' selects locations and must come first (at most one of " +
                                  SourceNames() + ")");
    }
  }
  if (!IsSource(spec.components.front().name))
    spec.stages.insert(spec.stages.begin(), Make(ParseSpecParams("none", "mask")));
  return spec;
}

PreparedMask PrepareMask(const MaskSpec& spec_in, const cv::Mat& image0) {
  MaskSpec storage;
  const MaskSpec& spec = Parsed(spec_in, &storage);
  PreparedMask p;
  const MaskComponent& source = *spec.stages.front();
  if (!source.NeedsOnlyImage0()) return p;
  if (image0.empty()) throw std::invalid_argument("mask '" + source.Resolved() + "' needs image 0");
  p.locations = source.LocationsFromImage(image0);
  p.has_locations = true;
  return p;
}

MaskResult ApplyMask(const MaskSpec& spec_in, const FlowField& flow, const MaskContext& ctx) {
  if (flow.flow.empty() || flow.flow.type() != CV_32FC2) {
    throw std::invalid_argument("mask: the flow must be a non-empty CV_32FC2 image");
  }
  if (!flow.confidence.empty() &&
      (flow.confidence.size() != flow.flow.size() || flow.confidence.type() != CV_32FC1)) {
    throw std::invalid_argument("mask: the confidence must be CV_32FC1 of the flow's size");
  }
  MaskSpec storage;
  const MaskSpec& spec = Parsed(spec_in, &storage);
  const MaskComponent& source = *spec.stages.front();
  const std::string source_name = source.Resolved().substr(0, source.Resolved().find(':'));

  MaskResult result;
  result.num_candidates = flow.flow.rows * flow.flow.cols;
  MaskCandidates cands;
  if (source.NeedsOnlyImage0() && ctx.prepared && ctx.prepared->has_locations) {
    cands.p = ctx.prepared->locations;
  } else if (source.NeedsOnlyImage0()) {
    if (!ctx.image0 || ctx.image0->empty())
      throw std::invalid_argument("mask '" + source_name + "' needs image 0 (`image0`)");
    if (ctx.image0->size() != flow.flow.size())
      throw std::invalid_argument("mask '" + source_name +
                                  "': image 0 and the flow differ in size");
    cands.p = source.LocationsFromImage(*ctx.image0);
  } else {
    cands.p = source.Locations(flow, ctx);
  }
  result.kept_after.emplace_back(source_name, static_cast<int>(cands.size()));
  result.parameters = source.Resolved();
  for (size_t i = 1; i < spec.stages.size(); ++i) {
    spec.stages[i]->Filter(flow, ctx, &cands);
    const std::string resolved = spec.stages[i]->Resolved();
    result.kept_after.emplace_back(resolved.substr(0, resolved.find(':')),
                                   static_cast<int>(cands.size()));
    result.parameters += "+" + resolved;
  }

  if (!flow.confidence.empty()) {
    result.score.reserve(cands.size());
    for (const auto& p : cands.p) {
      float v = 0;
      result.score.push_back(BilinearAt(flow.confidence, p.x(), p.y(), &v) ? v : 0.0);
    }
  } else if (!cands.fb_error.empty()) {
    result.score.reserve(cands.size());
    for (float e : cands.fb_error) result.score.push_back(1.0 / (1.0 + e));
  }
  result.locations = std::move(cands.p);
  return result;
}

Correspondences SampleFlow(const FlowField& flow, const MaskResult& mask) {
  if (flow.flow.empty() || flow.flow.type() != CV_32FC2) {
    throw std::invalid_argument("SampleFlow: the flow must be a non-empty CV_32FC2 image");
  }
  const bool scored = mask.score.size() == mask.locations.size() && !mask.score.empty();
  // Image 1 covers [-0.5, W - 0.5) x [-0.5, H - 0.5) (pixel centres at integers).
  const double xmax = flow.flow.cols - 0.5, ymax = flow.flow.rows - 0.5;
  Correspondences out;
  out.x0.reserve(mask.locations.size());
  out.x1.reserve(mask.locations.size());
  for (size_t i = 0; i < mask.locations.size(); ++i) {
    const Eigen::Vector2d& p = mask.locations[i];
    float f[2];
    if (!BilinearAt(flow.flow, p.x(), p.y(), f)) continue;
    const Eigen::Vector2d q(p.x() + f[0], p.y() + f[1]);
    if (!(q.x() >= -0.5 && q.y() >= -0.5 && q.x() < xmax && q.y() < ymax)) continue;
    out.x0.push_back(p);
    out.x1.push_back(q);
    if (scored) out.confidence.push_back(mask.score[i]);
  }
  return out;
}

}  // namespace twoview
