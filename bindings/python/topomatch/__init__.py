"""topomatch: retrieval of deformable 3D models by their topology, over the library's C ABI.

    import topomatch
    with topomatch.Context() as ctx:
        a = ctx.load_mesh("cat0.off").describe()
        b = ctx.load_mesh("cat1.off").describe()
        print(a.distance(b))

The shared library is the one next to this file (bundled by `pip install ./bindings/python`),
else TOPOMATCH_LIBRARY's (the file, or the folder holding libtopomatch.so), else the one installed
beside the package by CMake, else the system's library path. Every non-OK status raises
topomatch.Error carrying .status, .status_name and the library's .message.
"""

from ._capi import HEADER_VERSION, LibraryNotFound
from ._core import (CREATURES, CentreResult, Context, Error, Feature, Flow, Hit, Index, Match, Mesh, MeshInfo,
                    QueryStats, Signature, capabilities, signature_kind_info, status_string, version,
                    version_string)

__version__ = "%d.%d.%d" % HEADER_VERSION
__all__ = ["CREATURES", "CentreResult", "Context", "Error", "Feature", "Flow", "Hit", "Index", "LibraryNotFound",
           "Match", "Mesh", "MeshInfo", "QueryStats", "Signature", "capabilities", "signature_kind_info",
           "status_string", "version", "version_string"]
