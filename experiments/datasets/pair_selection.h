// Which frame pairs of a sequence or image set a dataset yields: the `pairs:` option shared by
// the TUM, Strecha and KITTI odometry readers.
//   adjacent   each usable frame with the next usable one (the default)
//   gap:K      frames exactly K apart in the sequence (frame1 - frame0 = K)
//   within:K   every pair at most K apart (gaps 1..K)
//   all        every pair
// Frames are named by their sequence index (TUM: line of rgb.txt in time order; Strecha: the
// sorted .camera files; KITTI: the frame number), the frame0 / frame1 of a result line. A
// frame without ground truth is not usable: `adjacent` steps over it, `gap:K` and `within:K`
// count it (so frame1 - frame0 is always the stated gap).
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace twoview::datasets {

class OptionsReader;

struct PairSelection {
  enum class Kind { kAdjacent, kGap, kWithin, kAll };
  Kind kind = Kind::kAdjacent;
  int k = 1;  // gap:K, within:K
};

// Parses "adjacent" | "gap:K" | "within:K" | "all" (K >= 1). Throws std::invalid_argument
// "<what>: expected adjacent, gap:K, within:K or all (K >= 1), got '<spec>'".
PairSelection ParsePairSelection(const std::string& spec, const std::string& what);
std::string ToString(const PairSelection& selection);

// Positions (a, b), a < b, into `frames` (the sequence indices of the usable frames, strictly
// increasing) of the selected pairs, ordered by a, then b. Throws naming `what` when frames
// are not increasing or the selection exceeds kMaxSelectedPairs.
std::vector<std::pair<int, int>> SelectPairs(const PairSelection& selection,
                                             const std::vector<int>& frames,
                                             const std::string& what);
// Pairs are listed up front, as synthetic pairs are: `all` on a 4541-frame KITTI sequence
// would be 10 million.
constexpr long kMaxSelectedPairs = 100000;

// The entry's `pairs` option (default `fallback`), checked, with a legacy `gap: K` option read
// as `pairs: gap:K` where the reader had one (TUM, KITTI); both given is an error.
std::string PairsOption(OptionsReader& o, const std::string& fallback, bool legacy_gap);

}  // namespace twoview::datasets
