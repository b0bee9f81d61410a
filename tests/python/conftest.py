import os
import sys

# The package from the build tree (CTest sets PYTHONPATH too; this lets `pytest tests/python` work by hand).
_build = os.environ.get("NTVARM_BUILD_DIR", os.path.join(os.path.dirname(__file__), "..", "..", "build"))
sys.path.insert(0, os.path.join(_build, "python"))
