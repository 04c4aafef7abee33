#!/usr/bin/env python3
"""Per-decision planning time and memory of dexplored at 5 robots on the forest
world (dmce+ppi+mh), run as a real swarm in a private network namespace.
Options: see `python -m dexplore.swarm.bench --help`."""
import sys

from dexplore.swarm.bench import main

if __name__ == "__main__":
    sys.exit(main())
