"""Paper-ready tables and figures from a sweep directory (DIR/results.csv and DIR/trials/).

``write_report`` writes DIR/report/: report.md (the Markdown tables and the
figures), one LaTeX table per kind (<table>.tex) and figures/*.png|pdf. It reads
the sweep through dexplore.sweep_results only, never dexplore.study.
"""
from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Dict, List, Optional, Sequence

from ..errors import DexploreError
from ..io import write_atomic
from ..sweep_results import load_trials, read_results, write_results
from .figures import FIGURES, figure_communication, figure_coverage, figure_knowledge, figure_scale, figure_sweeps
from .grouping import safe_name
from .tables import TABLES, Table, make_tables


@dataclasses.dataclass
class Report:
    """What write_report wrote."""

    out: Path
    tables: Dict[str, Table]
    files: List[Path]


def write_report(sweep_dir: "str | Path", out: "str | Path | None" = None, tables: Optional[Sequence[str]] = None,
                 figures: Optional[Sequence[str]] = None, formats: Sequence[str] = ("png", "pdf"),
                 results: "str | Path | None" = None) -> Report:
    """Tables (report.md, <table>.tex) and figures (figures/*.png|pdf) for a sweep directory."""
    root = Path(sweep_dir)
    if not root.is_dir():
        raise DexploreError(f"{root} is not a directory; give the --out DIR of a sweep")
    results_path = Path(results) if results else root / "results.csv"
    name, spec_report = root.name, {}
    if (root / "sweep.json").is_file():
        sweep, trials = load_trials(root)
        name = sweep.get("name", name)
        spec_report = sweep.get("report", {}) or {}
        if not results_path.is_file():
            write_results(root, trials)
    rows = read_results(results_path)
    if not rows:
        raise DexploreError(f"{results_path} has no finished trials yet")
    for kind, chosen, known in (("table", tables, TABLES), ("figure", figures, FIGURES)):
        for item in chosen or ():
            if item not in known:
                raise DexploreError(f"unknown {kind} '{item}'; known: {', '.join(known)}")
    for fmt in formats:
        if fmt not in ("png", "pdf", "svg"):
            raise DexploreError(f"unknown figure format '{fmt}'; use png, pdf or svg")
    tables = list(tables or spec_report.get("tables") or TABLES)
    figures = list(figures or spec_report.get("figures") or FIGURES)
    out_dir = Path(out) if out else root / "report"
    out_dir.mkdir(parents=True, exist_ok=True)
    fig_dir = out_dir / "figures"
    trials_dir = root / "trials" if (root / "trials").is_dir() else None

    made = make_tables(rows, tables)
    files: List[Path] = []
    for tname, table in made.items():
        path = out_dir / f"{tname}.tex"
        write_atomic(path, table.to_latex(label=f"tab:{safe_name(name)}-{tname}"))
        files.append(path)
    figs: List[Path] = []
    if "coverage" in figures:
        figs += figure_coverage(rows, trials_dir, fig_dir, formats)
    if "knowledge" in figures:
        figs += figure_knowledge(rows, trials_dir, fig_dir, formats)
    if "communication" in figures:
        figs += figure_communication(rows, fig_dir, formats)
    if "sweeps" in figures:
        figs += figure_sweeps(rows, fig_dir, formats)
    if "scale" in figures:
        figs += figure_scale(rows, fig_dir, formats)
    md = [f"# {name}", "", f"{len(rows)} trials from `{results_path.name}`.", ""]
    for table in made.values():
        md += [table.to_markdown()]
    pngs = [f for f in figs if f.suffix == ".png"] or [f for f in figs if f.suffix != ".pdf"]
    if pngs:
        md += ["## Figures", ""]
        for f in pngs:
            md += [f"![{f.stem}](figures/{f.name})", ""]
    md_path = out_dir / "report.md"
    write_atomic(md_path, "\n".join(md).rstrip() + "\n")
    return Report(out=out_dir, tables=made, files=[md_path] + files + figs)
