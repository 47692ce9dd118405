// UTF-8 checks for text that ends up in JSON: nlohmann::json refuses to dump a string that is
// not valid UTF-8 (type_error 316, an internal error far from the input), so command-line
// arguments, study configs and list files are checked where they are read.
#pragma once

#include <string>

namespace twoview {

// True when `text` is well-formed UTF-8 (RFC 3629: no overlong forms, no surrogates, at
// most U+10FFFF).
bool IsValidUtf8(const std::string& text);

// Throws InputError(what, ...) naming the byte offset of the first invalid sequence.
void CheckUtf8(const std::string& text, const std::string& what);

// `text` quoted for a one-line message: "abc", bytes outside printable ASCII as \xNN and at
// most `max_chars` characters ("..." after them), so a binary file cannot put raw bytes or
// newlines into an error.
std::string QuoteForMessage(const std::string& text, size_t max_chars = 24);

}  // namespace twoview
