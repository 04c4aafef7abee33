"""dexplore report: Markdown/LaTeX tables and PNG/PDF figures from a sweep directory."""
from __future__ import annotations

import sys


def register(sub) -> None:
    from ..report import FIGURES, TABLES

    p = sub.add_parser(
        "report",
        help="tables and figures from a sweep directory",
        description="Read DIR/results.csv (and the trials' time series) and write DIR/report/report.md "
                    "(Markdown tables + figures), one LaTeX table per kind (<table>.tex, booktabs) and "
                    "figures/*.png|pdf. Cells are mean ± std over seeds; '--' marks a threshold (T90/T95) "
                    "not reached in every run; the best value per column and world is bold.",
    )
    p.add_argument("dir", metavar="DIR", help="a sweep directory (dexplore sweep --out DIR)")
    p.add_argument("--out", metavar="OUT", help="output directory [DIR/report]")
    p.add_argument("--tables", metavar="LIST", help=f"comma-separated subset of {','.join(TABLES)} "
                                                    "[the sweep's [report] tables, else all]")
    p.add_argument("--figures", metavar="LIST", help=f"comma-separated subset of {','.join(FIGURES)} "
                                                     "[the sweep's [report] figures, else all]")
    p.add_argument("--formats", default="png,pdf", metavar="LIST", help="figure formats: png, pdf, svg [png,pdf]")
    p.set_defaults(func=main)


def _split(text):
    return [x.strip() for x in text.split(",") if x.strip()] if text else None


def main(args) -> int:
    from ..report import write_report

    report = write_report(args.dir, out=args.out, tables=_split(args.tables), figures=_split(args.figures),
                          formats=_split(args.formats) or ["png", "pdf"])
    for path in report.files:
        print(path)
    print(f"report: {len(report.tables)} tables, {sum(1 for f in report.files if f.parent.name == 'figures')} "
          f"figure files -> {report.out}", file=sys.stderr)
    return 0
