# The confidence model's Python package lives in learned/confidence/ (flat modules).
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "learned", "confidence"))
