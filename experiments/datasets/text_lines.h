// Whitespace-separated text files with errors that name the file and line.
#pragma once

#include <string>
#include <vector>

namespace twoview::datasets {

struct TextLine {
  int number = 0;  // 1-based line number in the file
  std::vector<std::string> tokens;
};

// Reads all lines that are not blank and do not start with '#'. Throws std::invalid_argument
// naming `path` when it cannot be opened.
std::vector<TextLine> ReadTokenLines(const std::string& path);

[[noreturn]] void ThrowAt(const std::string& path, int line, const std::string& message);

// Parses a finite number; throws naming file:line and the token otherwise.
double ParseNumber(const std::string& token, const std::string& path, int line);
// Parses tokens [first, first + count) as numbers.
std::vector<double> ParseNumbers(const TextLine& line, size_t first, size_t count,
                                 const std::string& path);

// `path` when absolute, else base_dir/path (lexically normalized).
std::string ResolvePath(const std::string& base_dir, const std::string& path);
bool IsFile(const std::string& path);
bool IsDirectory(const std::string& path);
// File name without its directory and last extension ("a/b/0001.png" -> "0001").
std::string Stem(const std::string& path);

}  // namespace twoview::datasets
