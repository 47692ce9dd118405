#include "experiments/datasets/pair_selection.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "experiments/datasets/options_reader.h"

namespace twoview::datasets {
namespace {

[[noreturn]] void BadSpec(const std::string& spec, const std::string& what) {
  std::string shown = spec.size() > 40 ? spec.substr(0, 37) + "..." : spec;
  throw std::invalid_argument(what + ": expected adjacent, gap:K, within:K or all (K >= 1), got '" +
                              shown + "'");
}

// K of "gap:K": digits only (no sign, no spaces), at most 9 of them.
int ParseK(const std::string& digits, const std::string& spec, const std::string& what) {
  if (digits.empty() || digits.size() > 9) BadSpec(spec, what);
  for (char c : digits)
    if (!std::isdigit(static_cast<unsigned char>(c))) BadSpec(spec, what);
  const int k = std::stoi(digits);
  if (k < 1) BadSpec(spec, what);
  return k;
}

}  // namespace

PairSelection ParsePairSelection(const std::string& spec, const std::string& what) {
  PairSelection s;
  if (spec == "adjacent") return s;
  if (spec == "all") {
    s.kind = PairSelection::Kind::kAll;
    return s;
  }
  for (const auto& [prefix, kind] :
       {std::pair<std::string, PairSelection::Kind>{"gap:", PairSelection::Kind::kGap},
        {"within:", PairSelection::Kind::kWithin}}) {
    if (spec.compare(0, prefix.size(), prefix) == 0) {
      s.kind = kind;
      s.k = ParseK(spec.substr(prefix.size()), spec, what);
      return s;
    }
  }
  BadSpec(spec, what);
}

std::string ToString(const PairSelection& s) {
  switch (s.kind) {
    case PairSelection::Kind::kAdjacent:
      return "adjacent";
    case PairSelection::Kind::kGap:
      return "gap:" + std::to_string(s.k);
    case PairSelection::Kind::kWithin:
      return "within:" + std::to_string(s.k);
    case PairSelection::Kind::kAll:
      return "all";
  }
  return "adjacent";
}

std::vector<std::pair<int, int>> SelectPairs(const PairSelection& s, const std::vector<int>& frames,
                                             const std::string& what) {
  const int n = static_cast<int>(frames.size());
  for (int i = 1; i < n; ++i)
    if (frames[i] <= frames[i - 1])
      throw std::invalid_argument(what + ": frame indices must increase (frame " +
                                  std::to_string(frames[i]) + " follows " +
                                  std::to_string(frames[i - 1]) + ")");
  std::vector<std::pair<int, int>> out;
  auto add = [&](int a, int b) {
    if (static_cast<long>(out.size()) >= kMaxSelectedPairs)
      throw std::invalid_argument(what + ": pairs '" + ToString(s) + "' selects more than " +
                                  std::to_string(kMaxSelectedPairs) + " pairs of the sequence's " +
                                  std::to_string(n) + " frames (use gap:K or within:K)");
    out.emplace_back(a, b);
  };
  for (int a = 0; a < n; ++a) {
    switch (s.kind) {
      case PairSelection::Kind::kAdjacent:
        if (a + 1 < n) add(a, a + 1);
        break;
      case PairSelection::Kind::kGap: {
        // The partner frame, if usable: frames are increasing, so a binary search finds it.
        const long want = static_cast<long>(frames[a]) + s.k;
        const auto it = std::lower_bound(frames.begin() + a + 1, frames.end(), want);
        if (it != frames.end() && *it == want) add(a, static_cast<int>(it - frames.begin()));
        break;
      }
      case PairSelection::Kind::kWithin:
        for (int b = a + 1; b < n && static_cast<long>(frames[b]) - frames[a] <= s.k; ++b)
          add(a, b);
        break;
      case PairSelection::Kind::kAll:
        for (int b = a + 1; b < n; ++b) add(a, b);
        break;
    }
  }
  return out;
}

std::string PairsOption(OptionsReader& o, const std::string& fallback, bool legacy_gap) {
  const bool has_gap = legacy_gap && o.Has("gap");
  if (has_gap && o.Has("pairs"))
    throw std::invalid_argument(
        o.what() + ": give either 'pairs' or 'gap' (gap: K is pairs: gap:K), not both");
  std::string spec = o.String("pairs", fallback);
  if (has_gap) {
    const int gap = o.Int("gap", 1);
    if (gap < 1)
      throw std::invalid_argument(o.what() + ": option 'gap' must be at least 1, got " +
                                  std::to_string(gap));
    spec = "gap:" + std::to_string(gap);
  }
  ParsePairSelection(spec, o.what() + ": option '" + std::string(has_gap ? "gap" : "pairs") + "'");
  return spec;
}

}  // namespace twoview::datasets
