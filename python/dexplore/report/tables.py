"""Tables of a sweep's results, in Markdown and LaTeX.

One row per method (and per value of every swept
parameter), grouped by world (and team size), each cell ``mean ± std`` over the
seeds (sample std; the mean alone for one run). A threshold time (T90/T95) is
"--" unless it was reached in every run of the cell. In every group, the best
value of a column is bold — lowest for times, overlap, payload (among the
methods that send plans) and knowledge gap; highest for coverage and knowledge
— compared as displayed; ties are all bold; no bold when fewer than two values
or all are equal.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Any, Dict, Iterable, List, Optional, Sequence, Tuple

import numpy as np

from ..errors import DexploreError
from .grouping import Layout, distinct_values, group_rows, layout, sort_worlds, value_label, value_sort_key

#: Table names, in output order.
TABLES = ("performance", "communication", "diagnostics")


@dataclasses.dataclass(frozen=True)
class Column:
    """A table column: a metric, how it is shown, and which way is better."""

    key: str
    title: str
    latex: str
    scale: float = 1.0
    digits: int = 1
    better: Optional[str] = None
    """"low", "high" or None (no bold)."""
    threshold: bool = False
    """A first-passage time: "--" unless reached in every run."""
    nonzero: bool = False
    """Best only among non-zero values (payload: methods that send no plans are not "best")."""


COLUMNS: Dict[str, Tuple[Column, ...]] = {
    "performance": (
        Column("t90_s", "T90 [s]", r"$T_{90}$ [s]", better="low", threshold=True),
        Column("t95_s", "T95 [s]", r"$T_{95}$ [s]", better="low", threshold=True),
        Column("coverage_final", "Coverage [%]", r"Coverage [\%]", scale=100.0, better="high"),
        Column("overlap", "Overlap [%]", r"Overlap [\%]", scale=100.0, better="low"),
        Column("overlap_t95", "Overlap@T95 [%]", r"Overlap@$T_{95}$ [\%]", scale=100.0, better="low",
               threshold=True),
        Column("tail_s", "Tail [s]", r"Tail [s]", better="low", threshold=True),
        # The seed's lifetime overlap: cells counted for a robot only when its own scan made them known to it.
        Column("overlap_mapped", "Mapped overlap [%]", r"Mapped overlap [\%]", scale=100.0, better="low"),
    ),
    "communication": (
        Column("payload_kBps", "Payload [kB/s]", r"Payload [kB/s]", digits=2, better="low", nonzero=True),
        Column("relay_fraction", "Relayed [%]", r"Relayed [\%]", scale=100.0),
        # The seed's relay share: of the source plans in use when planning.
        Column("relay_fraction_used", "Relayed, in use [%]", r"Relayed, in use [\%]", scale=100.0),
        Column("knowledge_mean", "Knowledge mean [%]", r"$K_\mathrm{mean}$ [\%]", scale=100.0, better="high"),
        Column("knowledge_worst", "Knowledge worst [%]", r"$K_\mathrm{worst}$ [\%]", scale=100.0, better="high"),
        Column("knowledge_gap", "Knowledge gap [%]", r"$K_\mathrm{gap}$ [\%]", scale=100.0, better="low"),
    ),
    "diagnostics": (
        Column("fresh_peer_plans_mean", "Fresh peer plans / iteration", r"Fresh peer plans", digits=2),
        Column("ppi_exposure_mean", "PPI exposure / rollout", r"PPI exposure", digits=3),
        Column("ppi_nonzero_fraction", "Non-zero exposure [%]", r"Non-zero exposure [\%]", scale=100.0),
        Column("mcts_iterations_per_decision", "Iterations / decision", r"Iterations / decision", digits=0),
        Column("fallback_fraction", "Fallback [%]", r"Fallback [\%]", scale=100.0),
        Column("ppi_changed_fraction", "PPI changed choice [%]", r"PPI changed [\%]", scale=100.0),
        Column("frontier_action_fraction", "Frontier actions [%]", r"Frontier actions [\%]", scale=100.0),
        Column("idle_fraction", "Idle [%]", r"Idle [\%]", scale=100.0),
    ),
}

TABLE_TITLES = {
    "performance": "Exploration performance",
    "communication": "Communication and knowledge",
    "diagnostics": "Planner diagnostics",
}


@dataclasses.dataclass
class Cell:
    mean: Optional[float]
    std: Optional[float]
    n: int
    digits: int
    bold: bool = False

    @property
    def missing(self) -> bool:
        return self.mean is None

    def rounded(self) -> Optional[float]:
        return None if self.mean is None else round(self.mean, self.digits)

    def text(self) -> str:
        if self.mean is None:
            return "--"
        if self.n <= 1 or self.std is None:
            return f"{self.mean:.{self.digits}f}"
        return f"{self.mean:.{self.digits}f} ± {self.std:.{self.digits}f}"

    def markdown(self) -> str:
        t = self.text()
        return f"**{t}**" if self.bold and not self.missing else t

    def latex(self) -> str:
        if self.mean is None:
            return "--"
        body = f"{self.mean:.{self.digits}f}"
        if self.n > 1 and self.std is not None:
            body += rf" \pm {self.std:.{self.digits}f}"
        return rf"$\mathbf{{{body}}}$" if self.bold else f"${body}$"


def summarize(values: Sequence[Any], column: Column) -> Cell:
    """mean ± sample std of a column's values over runs ("--" rules for thresholds)."""
    present = [float(v) * column.scale for v in values if isinstance(v, (int, float)) and not isinstance(v, bool)
               and math.isfinite(float(v))]
    if not present or (column.threshold and len(present) < len(values)):
        return Cell(None, None, len(values), column.digits)
    arr = np.asarray(present)
    std = float(arr.std(ddof=1)) if len(arr) > 1 else None
    return Cell(float(arr.mean()), std, len(arr), column.digits)


def mark_best(cells: List[Cell], better: Optional[str], nonzero: bool = False) -> None:
    """Bold the best displayed value(s) among cells (none when fewer than two values or all equal)."""
    if better is None:
        return
    candidates = [c for c in cells if not c.missing and not (nonzero and c.rounded() == 0)]
    shown = [c.rounded() for c in candidates]
    if len(shown) < 2 or len(set(shown)) == 1:
        return
    best = min(shown) if better == "low" else max(shown)
    for c in candidates:
        c.bold = c.rounded() == best


@dataclasses.dataclass
class Table:
    name: str
    title: str
    label_headers: List[str]
    columns: List[Column]
    groups: List[List[Tuple[List[str], List[Cell]]]]
    """Per condition: rows of (labels, cells); condition labels only on a group's first row."""
    seeds: List[int]
    """Distinct run counts per cell (usually one value: the number of seeds)."""

    def caption(self) -> str:
        n = f"{self.seeds[0]}" if len(self.seeds) == 1 else f"{min(self.seeds)}–{max(self.seeds)}"
        rules = []
        if any(c.threshold for c in self.columns):
            rules.append('"--": threshold not reached in every run')
        if any(c.better for c in self.columns):
            rules.append("bold: best per column within each group "
                         + "(" + ", ".join(f"{c.title.split(' [')[0]} {'lowest' if c.better == 'low' else 'highest'}"
                                           + (" non-zero" if c.nonzero else "")
                                           for c in self.columns if c.better) + ")")
        return f"{self.title}: mean ± std over {n} runs (seeds)" + ("; " + "; ".join(rules) if rules else "") + "."

    def to_markdown(self) -> str:
        headers = self.label_headers + [c.title for c in self.columns]
        align = ["---"] * len(self.label_headers) + ["---:"] * len(self.columns)
        lines = [f"### {self.title}", "", self.caption(), "",
                 "| " + " | ".join(headers) + " |", "| " + " | ".join(align) + " |"]
        for group in self.groups:
            for labels, cells in group:
                lines.append("| " + " | ".join(labels + [c.markdown() for c in cells]) + " |")
        return "\n".join(lines) + "\n"

    def to_latex(self, label: str = "") -> str:
        spec = "l" * len(self.label_headers) + "r" * len(self.columns)
        headers = [_tex(h) for h in self.label_headers] + [c.latex for c in self.columns]
        out = [r"% needs \usepackage{booktabs}", r"\begin{table}[t]", r"\centering",
               r"\caption{" + _tex(self.caption()).replace("±", r"$\pm$") + "}"]
        if label:
            out.append(r"\label{" + label + "}")
        out += [r"\begin{tabular}{" + spec + "}", r"\toprule", " & ".join(headers) + r" \\", r"\midrule"]
        for gi, group in enumerate(self.groups):
            if gi:
                out.append(r"\midrule")
            for labels, cells in group:
                out.append(" & ".join([_tex(x) for x in labels] + [c.latex() for c in cells]) + r" \\")
        out += [r"\bottomrule", r"\end{tabular}", r"\end{table}"]
        return "\n".join(out) + "\n"


def _tex(text: str) -> str:
    repl = {"\\": r"\textbackslash{}", "&": r"\&", "%": r"\%", "$": r"\$", "#": r"\#", "_": r"\_",
            "{": r"\{", "}": r"\}", "~": r"\textasciitilde{}", "^": r"\textasciicircum{}"}
    return "".join(repl.get(ch, ch) for ch in text)


_LABEL_TITLES = {"env": "World", "robots": "Robots", "method": "Method", "duration_s": "Duration [s]",
                 "relay_policy": "Relay policy"}


def build_table(rows: Sequence[Dict[str, Any]], name: str, columns: Optional[Sequence[Column]] = None,
                title: Optional[str] = None) -> Optional[Table]:
    """A table over the rows; None when none of its columns has data."""
    columns = list(columns if columns is not None else COLUMNS[name])
    # A threshold column stays when never reached (all "--"); other columns need a value somewhere.
    columns = [c for c in columns if any(r.get(c.key) is not None for r in rows)
               or (c.threshold and any(c.key in r for r in rows))]
    if not columns or not rows:
        return None
    lay = layout(rows)
    label_headers = [_LABEL_TITLES.get(k, k) for k in lay.shown_condition_keys] + \
        [_LABEL_TITLES.get(k, k) for k in lay.row_keys]
    groups = []
    counts = set()
    methods = distinct_values(rows, "method")
    by_cond = group_rows(rows, lay.condition_keys)
    for cond in _conditions_in_order(rows, lay):
        crow = by_cond[cond]
        by_row = group_rows(crow, lay.row_keys)
        entries = []
        for rkey, runs in _rows_in_order(by_row, methods):
            counts.add(len(runs))
            cells = [summarize([r.get(c.key) for r in runs], c) for c in columns]
            entries.append((rkey, cells))
        for ci, col in enumerate(columns):
            mark_best([cells[ci] for _, cells in entries], col.better, col.nonzero)
        group = []
        for i, (rkey, cells) in enumerate(entries):
            cond_labels = [value_label(k, v) if i == 0 else "" for k, v in zip(lay.condition_keys, cond)
                           if k in lay.shown_condition_keys]
            group.append((cond_labels + [value_label(k, v) for k, v in zip(lay.row_keys, rkey)], cells))
        groups.append(group)
    return Table(name=name, title=title or TABLE_TITLES.get(name, name), label_headers=label_headers,
                 columns=columns, groups=groups, seeds=sorted(counts))


def _rows_in_order(by_row: Dict[Tuple, List[Dict[str, Any]]], methods: List[Any]):
    """Methods in order of first appearance (the sweep's order), then parameter values ascending."""
    return sorted(by_row.items(),
                  key=lambda kv: (methods.index(kv[0][0]),) + tuple(value_sort_key(v) for v in kv[0][1:]))


def _has_signal(rows: Sequence[Dict[str, Any]], name: str) -> bool:
    """Diagnostics only when some planner reports them (non-zero)."""
    if name != "diagnostics":
        return True
    return any(isinstance(r.get(c.key), (int, float)) and r.get(c.key) for r in rows for c in COLUMNS[name])


def _conditions_in_order(rows, lay: Layout) -> List[Tuple]:
    groups = group_rows(rows, lay.condition_keys)
    envs = sort_worlds(distinct_values(rows, "env"))
    return sorted(groups, key=lambda c: (envs.index(c[0]),) + tuple(
        value_sort_key(v) for v in c[1:]))


def make_tables(rows: Sequence[Dict[str, Any]], names: Optional[Iterable[str]] = None) -> Dict[str, Table]:
    out: Dict[str, Table] = {}
    for name in (names or TABLES):
        if name not in COLUMNS:
            raise DexploreError(f"unknown table '{name}'; known: {', '.join(TABLES)}")
        if not _has_signal(rows, name):
            continue
        table = build_table(rows, name)
        if table is not None:
            out[name] = table
    return out
