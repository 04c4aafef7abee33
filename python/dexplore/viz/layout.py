"""The Foxglove layout shipped in docs/foxglove/ (built with foxglove.layouts, so it stays valid).

Regenerate: ``python -m dexplore.viz.layout docs/foxglove/dexplore.json``.
Left: the 3D panel over the team map with robots, trajectories, plans and radio
links (truth, per-robot beliefs, held plans and the PPI field can be switched on);
right: coverage, knowledge and payload plotted, the decisions log and the events log."""
from __future__ import annotations

import json
import sys
from pathlib import Path

from . import require
from .foxglove_out import (MAP_FRAME, TOPIC_DECISIONS, TOPIC_EVENTS, TOPIC_METRICS, TOPIC_PLANS, TOPIC_RADIO,
                           TOPIC_ROBOTS, TOPIC_TEAM_MAP, TOPIC_TRAJECTORIES, TOPIC_TRUTH, belief_topic,
                           held_plans_topic, ppi_topic)

#: Per-robot topics listed in the layout (switched off); more robots work, they are just not pre-listed.
LISTED_ROBOTS = 5


def build():
    fl = require("foxglove.layouts", "the Foxglove layout")
    occupancy = dict(color_mode="gradient", color_field="occupancy", gradient=("#ffffffff", "#202020ff"),
                     min_value=0.0, max_value=100.0, draw_behind=True, frame_locked=False)
    topics = {
        TOPIC_TEAM_MAP: fl.BaseRendererGridTopicSettings(visible=True, **occupancy),
        TOPIC_TRUTH: fl.BaseRendererGridTopicSettings(visible=False, **occupancy),
        TOPIC_ROBOTS: fl.BaseRendererSceneUpdateTopicSettings(visible=True),
        TOPIC_TRAJECTORIES: fl.BaseRendererSceneUpdateTopicSettings(visible=True),
        TOPIC_PLANS: fl.BaseRendererSceneUpdateTopicSettings(visible=True),
        TOPIC_RADIO: fl.BaseRendererSceneUpdateTopicSettings(visible=True),
    }
    for i in range(LISTED_ROBOTS):
        topics[belief_topic(i)] = fl.BaseRendererGridTopicSettings(visible=False, **occupancy)
        topics[held_plans_topic(i)] = fl.BaseRendererSceneUpdateTopicSettings(visible=False)
        topics[ppi_topic(i)] = fl.BaseRendererGridTopicSettings(
            visible=False, color_mode="colormap", color_field="ppi", color_map="turbo", min_value=0.0, max_value=1.0,
            explicit_alpha=0.6, frame_locked=False)
    three_d = fl.ThreeDeePanel(
        title="team map, robots, plans, radio",
        config=fl.ThreeDeeConfig(
            follow_tf=MAP_FRAME, fixed_frame=MAP_FRAME, topics=topics,
            camera_state=fl.ThreeDeeCameraState(perspective=False, distance=90.0, phi=0.0, theta_offset=0.0,
                                                target=(30.0, 30.0, 0.0))))
    metric = TOPIC_METRICS
    plot = fl.PlotPanel(title="coverage and knowledge", config=fl.PlotConfig(paths=[
        fl.PlotSeries(value=f"{metric}.coverage", label="team coverage"),
        fl.PlotSeries(value=f"{metric}.knowledge_mean", label="mean knowledge"),
    ]))
    payload = fl.PlotPanel(title="plan payload [kB/s]", config=fl.PlotConfig(paths=[
        fl.PlotSeries(value=f"{metric}.payload_kBps", label="payload kB/s"),
        fl.PlotSeries(value=f"{metric}.relay_fraction", label="relay fraction"),
    ]))
    decisions = fl.LogPanel(title="decisions", config=fl.LogConfig(topic_to_render=TOPIC_DECISIONS))
    events = fl.LogPanel(title="map merges and relays", config=fl.LogConfig(topic_to_render=TOPIC_EVENTS))
    right = fl.SplitContainer(direction="column", items=[
        fl.SplitItem(proportion=1.2, content=plot), fl.SplitItem(proportion=0.8, content=payload),
        fl.SplitItem(proportion=1.2, content=decisions), fl.SplitItem(proportion=0.8, content=events)])
    return fl.Layout(content=fl.SplitContainer(direction="row", items=[
        fl.SplitItem(proportion=2.0, content=three_d), fl.SplitItem(proportion=1.0, content=right)]))


def layout_json() -> str:
    """The layout as indented JSON (stable, so the committed file can be checked against it)."""
    return json.dumps(json.loads(build().to_json()), indent=2, sort_keys=True) + "\n"


def main(argv=None) -> int:
    import argparse

    parser = argparse.ArgumentParser(prog="python -m dexplore.viz.layout",
                                     description="Write the Foxglove layout of dexplore's recordings as JSON.")
    parser.add_argument("out", metavar="OUT.json", help="the layout file to write (e.g. docs/foxglove/dexplore.json)")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    Path(args.out).write_text(layout_json())
    print(f"wrote {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
