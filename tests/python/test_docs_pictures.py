"""The committed picture of the default run (docs/episode_default.png) shows today's default run:
its stamped metrics equal a fresh run's. When this fails, run scripts/docs_pictures.py."""
from pathlib import Path

from PIL import Image

from dexplore import EpisodeConfig, run_episode
from dexplore.plots import STAMPED, picture_stamp

PICTURE = Path(__file__).resolve().parents[2] / "docs" / "episode_default.png"


def test_the_default_runs_picture_is_current():
    stamped = Image.open(PICTURE).text
    assert all(f"dexplore:{k}" in stamped for k in STAMPED), "unstamped picture: run scripts/docs_pictures.py"
    fresh = picture_stamp(run_episode(EpisodeConfig()).metrics)
    stale = {k: (stamped[k], v) for k, v in fresh.items() if stamped[k] != v}
    assert not stale, f"docs/episode_default.png is stale (stamped, now): {stale}; run scripts/docs_pictures.py"
