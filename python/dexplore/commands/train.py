"""dexplore train marvel: train the learned baseline's policy (needs the ``learn`` extra)."""
from __future__ import annotations

import json
import sys


def register(sub) -> None:
    p = sub.add_parser(
        "train",
        help="train the learned baseline (marvel) with PPO",
        description="Train the MARVEL-style policy in the simulator (PPO, one policy shared by every robot, "
                    "a curriculum over open, forest, urban, tunnel and indoor worlds, TurtleBot3s indoors). OUT gets train_config.json, "
                    "checkpoint.pt after every iteration, policy.npz (use it with --set marvel.weights=...), "
                    "learning_curve.csv and learning_curve.png. Needs PyTorch: pip install 'dexplore[learn]'.",
    )
    p.add_argument("model", choices=["marvel"], help="what to train (marvel)")
    p.add_argument("--out", required=True, metavar="DIR", help="output directory")
    p.add_argument("--steps", type=int, metavar="N",
                   help="agent decisions in all, at least: training stops after the first PPO batch (whole "
                        "episodes, about steps_per_iteration decisions) that reaches N [1000000]")
    p.add_argument("--resume", action="store_true", help="continue the run in DIR from its checkpoint")
    p.add_argument("--seed", type=int, metavar="S", help="training seed [0]")
    p.add_argument("--config", metavar="FILE", help="JSON file of TrainConfig fields (e.g. a train_config.json)")
    p.add_argument("--workers", type=int, default=1, metavar="N",
                   help="rollout processes (the update stays in this one); the run is the same for any N [1]")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=main)


def main(args) -> int:
    import dataclasses

    from ..errors import DexploreError

    try:
        from ..rl.train import TrainConfig, Trainer
    except ImportError as err:
        raise DexploreError(f"{err}") from None
    fields = {f.name for f in dataclasses.fields(TrainConfig)}
    values = {}
    if args.config:
        try:
            with open(args.config) as f:
                values = json.load(f)
        except (OSError, ValueError) as err:
            raise DexploreError(f"--config {args.config}: {err}") from None
        unknown = sorted(set(values) - fields)
        if unknown:
            raise DexploreError(f"--config {args.config}: unknown keys {', '.join(unknown)}; known: "
                                f"{', '.join(sorted(fields))}")
    if args.resume and not args.config:
        from pathlib import Path

        saved = Path(args.out) / "train_config.json"
        if saved.exists():
            values = json.loads(saved.read_text())
    if args.steps is not None:
        values["steps"] = args.steps
    if args.seed is not None:
        values["seed"] = args.seed
    cfg = TrainConfig(**values)
    policy = Trainer(args.out, cfg, resume=args.resume, progress=not args.quiet, workers=args.workers).run()
    print(f"policy: {policy}", file=sys.stderr)
    return 0
