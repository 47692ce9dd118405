#include "experiments/datasets/text_lines.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "geometry/util/file_read.h"
#include "geometry/util/utf8.h"

namespace twoview::datasets {

std::vector<TextLine> ReadTokenLines(const std::string& path) {
  const std::string text_bytes = ReadFileBytes(path);
  CheckUtf8(text_bytes, path);  // names and paths of a list go into the results JSON
  std::istringstream in(text_bytes);
  std::vector<TextLine> lines;
  std::string text;
  int number = 0;
  while (std::getline(in, text)) {
    ++number;
    const auto first = text.find_first_not_of(" \t\r");
    if (first == std::string::npos || text[first] == '#') continue;
    TextLine line;
    line.number = number;
    std::istringstream tokens(text);
    std::string token;
    while (tokens >> token) line.tokens.push_back(token);
    lines.push_back(std::move(line));
  }
  return lines;
}

void ThrowAt(const std::string& path, int line, const std::string& message) {
  throw std::invalid_argument(path + ":" + std::to_string(line) + ": " + message);
}

double ParseNumber(const std::string& token, const std::string& path, int line) {
  char* end = nullptr;
  const double v = std::strtod(token.c_str(), &end);
  if (token.empty() || end != token.c_str() + token.size() || !std::isfinite(v))
    ThrowAt(path, line, "\"" + token + "\" is not a finite number");
  return v;
}

std::vector<double> ParseNumbers(const TextLine& line, size_t first, size_t count,
                                 const std::string& path) {
  if (line.tokens.size() < first + count)
    ThrowAt(path, line.number, "expected at least " + std::to_string(first + count) + " fields");
  std::vector<double> v;
  for (size_t i = first; i < first + count; ++i)
    v.push_back(ParseNumber(line.tokens[i], path, line.number));
  return v;
}

std::string ResolvePath(const std::string& base_dir, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute() || base_dir.empty()) return p.lexically_normal().string();
  return (std::filesystem::path(base_dir) / p).lexically_normal().string();
}

bool IsFile(const std::string& path) { return std::filesystem::is_regular_file(path); }
bool IsDirectory(const std::string& path) { return std::filesystem::is_directory(path); }
std::string Stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

}  // namespace twoview::datasets
