"""`python -m stackjax.train`'s command line, training PointReach instead of the
stacking env: what the sweep's tests launch in its place (the stacking env takes
minutes to compile on a CI CPU, PointReach seconds).

  python tests/helpers/reach_cli.py --blocks 2 --curriculum direct ... (stackjax.train's flags)
"""

from __future__ import annotations

import sys

from stackjax import train
from tests.helpers.reach_train import reach_envs

if __name__ == "__main__":
    train.main(sys.argv[1:], make_env=reach_envs)
