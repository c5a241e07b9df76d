"""`python -m lidar_refine`: the lidar-refine command line, with LAZ through laspy."""

import sys

from ._files import main

sys.exit(main())
