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

}  // namespace twoview
