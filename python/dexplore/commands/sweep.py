"""dexplore sweep: run a seed-matched grid of episodes, resumably, on local processes or a Dask cluster."""
from __future__ import annotations

import sys


def register(sub) -> None:
    p = sub.add_parser(
        "sweep",
        help="run a sweep of episodes (methods x worlds x team sizes x seeds x parameters)",
        description="Expand a TOML/YAML sweep file ([base] episode config, [grid] and optional [[variants]]) "
                    "into trials and run every unfinished one. Each trial is written atomically to "
                    "DIR/trials/<id>/ (metrics.json, timeseries.csv); re-running the same command skips "
                    "finished trials, so an interrupted sweep resumes. DIR/results.csv gathers one row per "
                    "finished trial. Seeds are matched across methods (same world and starts).",
    )
    p.add_argument("config", metavar="CONFIG", help="sweep file (.toml, .yaml), e.g. configs/main.toml")
    p.add_argument("--out", metavar="DIR", help="sweep directory [runs/sweeps/<sweep name>]")
    p.add_argument("--workers", type=int, metavar="K",
                   help="local worker processes [the usable cores]; ignored with --scheduler")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run on a Dask distributed cluster, e.g. tcp://10.0.0.1:8786 (workers need dexplore "
                        "installed; results come back here, no shared filesystem needed)")
    p.add_argument("--connect-timeout", type=float, default=30.0, metavar="SECONDS",
                   help="how long to wait for the Dask scheduler, seconds [30]")
    p.add_argument("--dry-run", action="store_true", help="validate and list the trials (id, fields), run nothing")
    p.add_argument("--report", action="store_true", help="run `dexplore report DIR` when the sweep is done")
    p.add_argument("--record", action="store_true",
                   help="also record each trial that runs for Foxglove: DIR/trials/<id>/episode.mcap "
                        "(needs the viz extra; about 1-2 MB per trial)")
    p.add_argument("--quiet", action="store_true", help="no progress bar or summary")
    p.set_defaults(func=main)


def main(args) -> int:
    from ..study.runner import run_sweep
    from ..study.spec import load_sweep

    spec = load_sweep(args.config)
    trials = spec.expand()
    if args.dry_run:
        for t in trials:
            fields = "  ".join(f"{k}={v}" for k, v in t.fields.items())
            print(f"{t.id}  {fields}" + (f"  [{';'.join(t.variants)}]" if t.variants else ""))
        print(f"{len(trials)} trials", file=sys.stderr)
        return 0
    out = args.out or f"runs/sweeps/{spec.name}"
    outcome = run_sweep(spec, out, workers=args.workers, scheduler=args.scheduler, progress=not args.quiet,
                        record=args.record,
                        trials=trials, connect_timeout_s=args.connect_timeout)
    if args.report:
        from ..report import write_report

        report = write_report(out)
        if not args.quiet:
            print(f"report: {report.out / 'report.md'} ({len(report.files)} files)", file=sys.stderr)
    return 1 if outcome.failed else 0
