#include "experiments/io/matches_file.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "experiments/io/pose_json.h"

namespace twoview {
namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

constexpr int kColumns = 7;

std::vector<double> Row(const SavedMatches& s, size_t i) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto& m = s.matches;
  return {m.x0[i].x(),
          m.x0[i].y(),
          m.x1[i].x(),
          m.x1[i].y(),
          i < s.inliers.size() ? double(s.inliers[i] != 0) : 0.0,
          i < s.sampson_px.size() ? s.sampson_px[i] : nan,
          i < m.confidence.size() ? m.confidence[i] : nan};
}

// NumPy's format 1.0: magic, version, header length, a dict padded with spaces to a multiple
// of 64 bytes and ending in '\n', then the raw little-endian data (x86 and ARM are).
std::string NpyText(const SavedMatches& s) {
  const size_t n = s.matches.size();
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (" + std::to_string(n) +
                       ", " + std::to_string(kColumns) + "), }";
  const size_t unpadded = 10 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header += '\n';
  std::string out("\x93NUMPY\x01\x00", 8);
  out += static_cast<char>(header.size() & 0xff);
  out += static_cast<char>(header.size() >> 8);
  out += header;
  for (size_t i = 0; i < n; ++i) {
    for (double v : Row(s, i)) {
      char bytes[sizeof(double)];
      std::memcpy(bytes, &v, sizeof(double));
      out.append(bytes, sizeof(double));
    }
  }
  return out;
}

std::string CsvText(const SavedMatches& s) {
  std::ostringstream out;
  out.precision(17);
  out << kSavedMatchColumns << "\n";
  for (size_t i = 0; i < s.matches.size(); ++i) {
    const std::vector<double> row = Row(s, i);
    for (int c = 0; c < kColumns; ++c) {
      if (c) out << ",";
      if (std::isnan(row[c]))
        out << "nan";
      else
        out << row[c];
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace

void CheckMatchesPath(const std::string& path, const std::string& option) {
  if (!EndsWith(path, ".npy") && !EndsWith(path, ".csv"))
    throw std::invalid_argument(option + " " + path + ": unsupported extension (use .npy or .csv)");
}

void WriteSavedMatches(const std::string& path, const SavedMatches& saved) {
  CheckMatchesPath(path, "--save-matches");
  WriteFileAtomic(path, EndsWith(path, ".npy") ? NpyText(saved) : CsvText(saved));
}

}  // namespace twoview
