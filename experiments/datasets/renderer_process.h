// Running the renderer of rendered datasets (learned/confidence/render_dataset.py) from C++.
#pragma once

#include <string>
#include <vector>

namespace twoview::datasets {

// render_dataset.py: $TWOVIEW_RENDERER, else PREFIX/share/twoview/confidence/ of an installed
// library, else the source tree's copy compiled in. Throws InputError naming `what` and the
// places looked in when none exists.
std::string RendererScript(const std::string& what);
// The interpreter: $TWOVIEW_PYTHON, else /usr/bin/python3 (Debian's numpy and OpenCV).
std::string RendererPython();

// Runs argv[0] with the arguments (no shell), stdin from /dev/null, its stderr on ours (the
// renderer's progress) and its stdout captured and returned; *exit_code gets the exit status
// (-1 when it was killed by a signal). Throws std::runtime_error when it cannot be started.
std::string RunCapturingStdout(const std::vector<std::string>& argv, int* exit_code);

}  // namespace twoview::datasets
