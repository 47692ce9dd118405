# The confidence model's Python package lives in learned/confidence/ (flat modules).
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "learned", "confidence"))

# Python names in Python errors: every ValueError / TypeError / RuntimeError a test of this
# folder expects (pytest.raises) is recorded, and a test fails when one names a command-line
# flag ("--threshold-px") or a C++ type instead of the keyword a Python user wrote
# (test_python_messages.py holds the list and the broad set of bad calls).
import re  # noqa: E402

import pytest  # noqa: E402
from _pytest import python_api  # noqa: E402

CLI_FLAG = re.compile(r"--[a-z]")
CXX_NAME = re.compile(r"\b(MaskContext|MaskSpec|SpecParams|FlowField|PosePipeline\w*|RelativePoseOptions|"
                      r"EssentialSolverEntry|Correspondences|NormalizedMatches|std::\w+|cv::\w+|Eigen::\w+|"
                      r"twoview::\w+|pybind11::\w+)\b")
RAISED = []
_exit = python_api.RaisesContext.__exit__


def _recording_exit(self, exc_type, exc_value, tb):
    if exc_value is not None and isinstance(exc_value, (ValueError, TypeError, RuntimeError)):
        RAISED.append(str(exc_value))
    return _exit(self, exc_type, exc_value, tb)


python_api.RaisesContext.__exit__ = _recording_exit


def python_message_problems(message):
    """What in `message` a Python user did not write: CLI flags, C++ type names."""
    return CLI_FLAG.findall(message) + CXX_NAME.findall(message)


@pytest.fixture(autouse=True)
def _errors_name_python_keywords():
    start = len(RAISED)
    yield
    bad = [m for m in RAISED[start:] if python_message_problems(m)]
    assert not bad, f"messages naming flags or C++ types instead of Python keywords: {bad}"
