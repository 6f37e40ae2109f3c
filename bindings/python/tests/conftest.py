# pytest setup: the package from this source tree, and the shared library from TOPOMATCH_LIBRARY
# (scripts/test_bindings.sh sets it to the build directory under test).
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(here))
sys.path.insert(0, here)
