#!/usr/bin/env python3
"""Regenerates the committed pictures that document a default run: docs/episode_default.png, the
README's picture of `dexplore run` on its defaults (forest, 5 robots, dmce+ppi+mh, seed 1).

The picture carries the run's metrics in its PNG text chunks (dexplore.plots.picture_stamp);
tests/python/test_docs_pictures.py re-runs the default episode and fails when they no longer match,
i.e. when this script must be run again (after a change of behaviour that moves the default run).
"""
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parents[1] / "docs"


def main() -> int:
    from dexplore import EpisodeConfig, run_episode
    from dexplore.plots import plot_episode

    result = run_episode(EpisodeConfig())
    out = plot_episode(result, DOCS / "episode_default.png")
    print(f"wrote {out} (T95 {result.metrics['t95_s']} s, coverage {result.metrics['coverage_final']:.4f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
