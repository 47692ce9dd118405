// Whole-file reads for untrusted inputs. Streams report a folder given as a file only when
// the first read fails ("basic_filebuf::underflow", naming nothing) and block on a FIFO; this
// reader checks the file type first and names the file in every error.
#pragma once

#include <cstddef>
#include <string>

#include "geometry/util/input_limits.h"

namespace twoview {

// The bytes of the regular file `path`. Throws InputError(what, ...) when it does not exist,
// is a folder or another non-regular file, cannot be read, or is larger than max_bytes.
// `what` names the input in messages (default: the path).
std::string ReadFileBytes(const std::string& path, const std::string& what = "",
                          size_t max_bytes = kMaxInputFileBytes);

// True when `path` names an existing regular file (following links).
bool IsRegularFile(const std::string& path);

}  // namespace twoview
