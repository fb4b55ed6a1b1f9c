"""Checks a walk's log against the walking criteria (biped_drake.walk_checks says which).

    python scripts/check_walk.py out/walk/log.npz [--min-strides 53] [--duration 100]

Exits 0 if every check passes, 1 if any fails, 2 if the arguments or the log are unusable.
"""

import sys

from biped_drake.walk_checks import main

if __name__ == "__main__":
    sys.exit(main())
