"""How result rows group: conditions (world, team size) and, within one, rows (method, swept parameters).

Shared by the tables and the figures, so both group and label a sweep alike.
"""
from __future__ import annotations

import dataclasses
import re
from typing import Any, Dict, List, Sequence, Tuple

#: Preferred order of generated worlds (others follow in order of appearance).
WORLD_ORDER = ("open", "forest", "urban", "tunnel")


def override_columns(rows: Sequence[Dict[str, Any]]) -> List[str]:
    """Swept parameter columns ("group.field") present in the rows."""
    cols: List[str] = []
    for r in rows:
        for k in r:
            if "." in k and k not in cols:
                cols.append(k)
    return cols


def distinct_values(rows: Sequence[Dict[str, Any]], key: str) -> List[Any]:
    """The values of a column, in order of first appearance (the sweep's order)."""
    out: List[Any] = []
    for r in rows:
        v = r.get(key)
        if v not in out:
            out.append(v)
    return out


def sort_worlds(envs: List[Any]) -> List[Any]:
    """Generated worlds in WORLD_ORDER, then the others as they appear."""
    def rank(e):
        return (WORLD_ORDER.index(e) if e in WORLD_ORDER else len(WORLD_ORDER), envs.index(e))

    return sorted(envs, key=rank)


@dataclasses.dataclass
class Layout:
    """Which fields group the table (conditions) and which tell rows apart."""

    condition_keys: List[str]
    row_keys: List[str]
    shown_condition_keys: List[str]


def layout(rows: Sequence[Dict[str, Any]]) -> Layout:
    """Conditions: world, team size and any other varying top-level field; rows: method, relay policy and
    parameters, where they vary."""
    cond = ["env", "robots"]
    for k in ("duration_s",):
        if len(distinct_values(rows, k)) > 1:
            cond.append(k)
    # A swept relay policy tells rows apart like a swept parameter (else its runs would pool).
    row_keys = ["method"] + [k for k in ("relay_policy",) if len(distinct_values(rows, k)) > 1] + \
        [k for k in override_columns(rows) if len(distinct_values(rows, k)) > 1]
    shown = ["env"] + [k for k in cond[1:] if len(distinct_values(rows, k)) > 1]
    return Layout(condition_keys=cond, row_keys=row_keys, shown_condition_keys=shown)


def group_rows(rows: Sequence[Dict[str, Any]], keys: Sequence[str]) -> Dict[Tuple, List[Dict[str, Any]]]:
    """Rows by their values of keys, groups in order of first appearance."""
    out: Dict[Tuple, List[Dict[str, Any]]] = {}
    for r in rows:
        out.setdefault(tuple(r.get(k) for k in keys), []).append(r)
    return out


def value_sort_key(v: Any):
    """Numbers ascending, then anything else by its text (a column may mix both)."""
    return (0, v, "") if isinstance(v, (int, float)) and not isinstance(v, bool) else (1, 0, str(v))


def value_label(key: str, value: Any) -> str:
    """A value as a table cell, legend entry or file name part shows it (1.0 -> "1", None -> "")."""
    if value is None:
        return ""
    if isinstance(value, float):
        return f"{value:g}"
    return str(value)


def safe_name(text: str) -> str:
    """Text usable in a file name or a LaTeX label."""
    return re.sub(r"[^A-Za-z0-9_.+-]+", "_", text)
