"""The reference xacro expansion for dynctl's xacro tests: PyPI's `xacro` (pinned in
scripts/setup-python.sh), run as its command line (`xacro FILE NAME:=VALUE ...`).

`$(find PKG)` resolves through ROS 2's ament index, which PyPI does not ship: this script
installs a stand-in `ament_index_python.packages` that reads the packages from the environment
variable DYNCTL_XACRO_PACKAGES (`NAME=DIR` pairs separated by the platform's path separator),
the map dynctl's `XacroOptions::packages` takes.
"""

import os
import sys
import types


def share_directory(package):
    for pair in os.environ.get("DYNCTL_XACRO_PACKAGES", "").split(os.pathsep):
        name, _, directory = pair.partition("=")
        if name == package:
            return os.path.abspath(directory)
    raise LookupError("package not found: " + package)


ament = types.ModuleType("ament_index_python")
packages = types.ModuleType("ament_index_python.packages")
packages.get_package_share_directory = share_directory
ament.packages = packages
sys.modules["ament_index_python"] = ament
sys.modules["ament_index_python.packages"] = packages

import xacro  # noqa: E402  (after the stand-in is installed)

if __name__ == "__main__":
    sys.argv[0] = "xacro"
    xacro.main()
