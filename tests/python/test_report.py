"""Reports: table rules (mean ± std, "--", bold best) on a hand-made table; tables and figures from a sweep."""
import concurrent.futures as cf
import csv
import subprocess
import sys
from pathlib import Path

import pytest
from PIL import Image

import dexplore
from dexplore import report
from dexplore.report import figures, tables
from dexplore.study.runner import run_sweep
from dexplore.sweep_results import read_results

REPO = Path(__file__).resolve().parents[2]
SMOKE = REPO / "configs" / "smoke.toml"


def row(method, env, seed, robots=5, **metrics):
    base = {"trial_id": f"{method}-{env}-{robots}-{seed}", "variants": "", "method": method, "env": env,
            "robots": robots, "seed": seed, "duration_s": 450.0, "t90_s": None, "t95_s": None,
            "coverage_final": 0.5, "overlap": 0.5, "payload_kBps": 0.0, "relay_fraction": 0.0,
            "knowledge_mean": 0.5, "knowledge_worst": 0.5, "knowledge_gap": 0.0}
    base.update(metrics)
    return base


@pytest.fixture
def hand_made():
    """forest: A, B, C over 3 seeds; urban: A alone."""
    rows = []
    for i, seed in enumerate((1, 2, 3)):
        rows.append(row("A", "forest", seed, t90_s=[100.0, 110.0, 120.0][i], t95_s=200.0 + i,
                        coverage_final=[0.90, 0.92, 0.94][i], overlap=0.5, payload_kBps=1.5))
        rows.append(row("B", "forest", seed, t90_s=[90.0, None, 95.0][i], t95_s=None,
                        coverage_final=0.80, overlap=0.6, payload_kBps=0.25))
        rows.append(row("C", "forest", seed, t90_s=[105.0, 106.0, 107.0][i], t95_s=150.0,
                        coverage_final=0.95, overlap=0.5, payload_kBps=0.25))
        rows.append(row("A", "urban", seed, t90_s=300.0 + i, t95_s=None, coverage_final=0.9))
    return rows


def md_rows(table):
    """{(world, method): [cell markdown, ...]} with the world carried down the group."""
    out, world = {}, None
    for line in table.to_markdown().splitlines():
        if not line.startswith("| ") or line.startswith("| World") or line.startswith("| ---"):
            continue
        cells = [c.strip() for c in line.strip("|").split("|")]
        world = cells[0] or world
        out[(world, cells[1])] = cells[2:]
    return out


def test_mean_std_dashes_and_bold(hand_made):
    table = tables.build_table(hand_made, "performance")
    assert table.label_headers == ["World", "Method"]
    cells = md_rows(table)
    # T90: sample std; B missed T90 once -> "--" (never bold); lowest shown mean (C, 106) is bold
    assert cells[("forest", "A")][0] == "110.0 ± 10.0"
    assert cells[("forest", "B")][0] == "--"
    assert cells[("forest", "C")][0] == "**106.0 ± 1.0**"
    # T95: B never reached it
    assert cells[("forest", "B")][1] == "--" and cells[("forest", "C")][1] == "**150.0 ± 0.0**"
    # coverage in percent, highest bold
    assert cells[("forest", "C")][2] == "**95.0 ± 0.0**" and cells[("forest", "A")][2] == "92.0 ± 2.0"
    # overlap: a tie for the lowest -> both bold
    assert cells[("forest", "A")][3] == "**50.0 ± 0.0**" and cells[("forest", "C")][3] == "**50.0 ± 0.0**"
    assert cells[("forest", "B")][3] == "60.0 ± 0.0"
    # a group of one row has no bold; T95 not reached -> "--"
    assert cells[("urban", "A")] == ["301.0 ± 1.0", "--", "90.0 ± 0.0", "50.0 ± 0.0"]
    assert [k for k in cells] == [("forest", "A"), ("forest", "B"), ("forest", "C"), ("urban", "A")]


def test_no_bold_when_all_equal_and_lowest_payload(hand_made):
    comm = md_rows(tables.build_table(hand_made, "communication"))
    assert comm[("forest", "B")][0] == "**0.25 ± 0.00**" and comm[("forest", "C")][0] == "**0.25 ± 0.00**"
    assert comm[("forest", "A")][0] == "1.50 ± 0.00"
    assert all("**" not in c for c in comm[("forest", "A")][2:])  # knowledge all equal: nothing is best
    assert all("**" not in c for cells in comm.values() for c in cells[1:2])  # relay fraction is never bold


def test_zero_payload_is_not_best(hand_made):
    rows = hand_made + [row("D", "forest", s, payload_kBps=0.0) for s in (1, 2, 3)]
    comm = md_rows(tables.build_table(rows, "communication"))
    assert comm[("forest", "D")][0] == "0.00 ± 0.00"  # sends no plans: not the "best" payload
    assert comm[("forest", "B")][0] == "**0.25 ± 0.00**"


def test_never_reached_threshold_keeps_its_column():
    rows = [row("A", "open", s, t90_s=None) for s in (1, 2)] + [row("B", "open", s, t90_s=None) for s in (1, 2)]
    table = tables.build_table(rows, "performance")
    assert [c.key for c in table.columns][:2] == ["t90_s", "t95_s"]
    assert all(cells[:2] == ["--", "--"] for cells in md_rows(table).values())


def test_latex_table(hand_made):
    tex = tables.build_table(hand_made, "performance").to_latex(label="tab:x")
    assert r"\begin{tabular}{llrrrr}" in tex and r"\label{tab:x}" in tex
    assert r"forest & A & $110.0 \pm 10.0$ & $201.0 \pm 1.0$ & $92.0 \pm 2.0$ & $\mathbf{50.0 \pm 0.0}$ \\" in tex
    assert r" & B & -- & -- & $80.0 \pm 0.0$ & $60.0 \pm 0.0$ \\" in tex
    assert r"$\mathbf{106.0 \pm 1.0}$" in tex
    assert tex.count(r"\midrule") == 2  # after the header and between the two worlds
    assert r"T_{90}" in tex and r"[\%]" in tex


def test_single_run_shows_the_mean_only():
    cell = tables.summarize([0.5], tables.COLUMNS["performance"][2])
    assert cell.text() == "50.0"


def test_team_sizes_and_parameters_become_columns():
    rows = [row("A", "forest", s, robots=n, t90_s=100.0 + n, **{"ppi.sigma_m": sig})
            for s in (1, 2) for n in (5, 8) for sig in (0.5, 1.0)]
    table = tables.build_table(rows, "performance")
    assert table.label_headers == ["World", "Robots", "Method", "ppi.sigma_m"]
    lines = [line for line in table.to_markdown().splitlines() if line.startswith("| forest") or line.startswith("|  |")]
    assert len(lines) == 4 and lines[0].startswith("| forest | 5 | A | 0.5 |") and "| 8 | A | 0.5 |" in lines[2]


def test_swept_relay_policies_get_rows_of_their_own():
    rows = [row("dmce+mh", "open", s, relay_policy=p, t95_s=t + s, payload_kBps=kb)
            for s in (1, 2) for p, t, kb in (("flood-latest", 60.0, 9.0), ("adaptive-gossip:12", 61.0, 3.0))]
    rows += [row("dmce", "open", s, relay_policy="", t95_s=70.0, payload_kBps=1.0) for s in (1, 2)]
    table = tables.build_table(rows, "performance")
    assert table.label_headers == ["World", "Method", "Relay policy"]
    assert table.seeds == [2]  # two runs per row: the policies are not pooled
    cells = {tuple(c for c in labels[1:]): cells for labels, cells in table.groups[0]}
    assert set(cells) == {("dmce+mh", "flood-latest"), ("dmce+mh", "adaptive-gossip:12"), ("dmce", "")}
    assert "61.5" in cells[("dmce+mh", "flood-latest")][1].text()  # T95 mean of 61 and 62
    assert "62.5" in cells[("dmce+mh", "adaptive-gossip:12")][1].text()


def write_csv(path, rows):
    cols = list(dict.fromkeys(k for r in rows for k in r))
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols)
        w.writeheader()
        for r in rows:
            w.writerow({k: "" if r.get(k) is None else r.get(k) for k in cols})


def test_report_makes_only_figures_with_data(tmp_path, hand_made):
    rows = [dict(r, **{"ppi.lambda_ppi": lam}) for r in hand_made for lam in (0.1, 1.0) if r["method"] == "A"]
    rows += [r for r in hand_made if r["method"] != "A"]
    d = tmp_path / "sweep"
    d.mkdir()
    write_csv(d / "results.csv", rows)
    rep = report.write_report(d)
    names = sorted(p.name for p in rep.files)
    assert "report.md" in names and "performance.tex" in names and "communication.tex" in names
    assert "diagnostics.tex" not in names  # no planner reports diagnostics
    # no time series -> no coverage or knowledge figures; payload > 0 -> communication; lambda varies -> sweep
    assert not any(n.startswith(("coverage", "knowledge")) for n in names)
    assert {"communication_r5.png", "communication_r5.pdf", "sweep_ppi.lambda_ppi.png",
            "sweep_ppi.lambda_ppi.pdf"} <= set(names)
    md = (d / "report" / "report.md").read_text()
    assert "![communication_r5](figures/communication_r5.png)" in md and "| ppi.lambda_ppi |" in md


def test_unknown_table_is_an_error(tmp_path, hand_made):
    write_csv(tmp_path / "results.csv", hand_made)
    with pytest.raises(dexplore.DexploreError, match="unknown table 'speed'"):
        report.write_report(tmp_path, tables=["speed"])


@pytest.fixture(scope="module")
def smoke_sweep(tmp_path_factory):
    out = tmp_path_factory.mktemp("report") / "smoke"
    with cf.ThreadPoolExecutor(2) as ex:
        outcome = run_sweep(SMOKE, out, executor=ex, progress=False)
    assert not outcome.failed
    return out


def test_report_from_smoke_sweep(smoke_sweep):
    p = subprocess.run([sys.executable, "-m", "dexplore.cli", "report", str(smoke_sweep)], capture_output=True,
                       text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    rep = smoke_sweep / "report"
    figs = sorted(f.name for f in (rep / "figures").iterdir())
    assert figs == ["coverage_r3.pdf", "coverage_r3.png", "knowledge_r3.pdf", "knowledge_r3.png",
                    "sweep_frontier.replan_period_s.pdf", "sweep_frontier.replan_period_s.png"]  # frontier sends no plans
    for f in (rep / "figures").glob("*.png"):
        with Image.open(f) as im:
            assert im.size[0] > 300 and im.size[1] > 200
    for f in (rep / "figures").glob("*.pdf"):
        assert f.read_bytes()[:5] == b"%PDF-"
    md = (rep / "report.md").read_text()
    assert "| World | Method | frontier.replan_period_s |" in md
    assert md.count("| forest | frontier |") == 2 and md.count("| urban | frontier |") == 2  # two tables
    assert (rep / "performance.tex").read_text().count(r"\midrule") == 2
    rows = read_results(smoke_sweep / "results.csv")
    for r in rows:  # knowledge at T95 from the time series is within the run's knowledge range
        k = figures.knowledge_at_t95(r, figures._timeseries(smoke_sweep / "trials", r["trial_id"]))
        assert len(k) == 3 and min(k) == pytest.approx(r["knowledge_worst"], abs=0.02)


def test_report_cli_errors(tmp_path):
    p = subprocess.run([sys.executable, "-m", "dexplore.cli", "report", str(tmp_path / "nope")],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and "not a directory" in p.stderr and "Traceback" not in p.stderr


def test_scale_figure_plots_every_policy_against_team_size(tmp_path):
    rows = []
    for n in (5, 12, 25):
        for policy in ("flood-latest", "hop-limited:2"):
            for seed in (1, 2):
                rows.append(row("dmce+mh", "open", seed, robots=n, relay_policy=policy, t95_s=100.0 + n,
                                payload_kBps=0.5 * n * n, payload_kBps_per_robot=0.5 * n, relay_fraction=0.3))
        rows.append(row("dmce", "open", 1, robots=n, t95_s=120.0, payload_kBps=0.2 * n, payload_kBps_per_robot=0.2))
    files = figures.figure_scale(rows, tmp_path, ["png"])
    assert [f.name for f in files] == ["scale_open.png"]
    with Image.open(files[0]) as im:
        assert im.size[0] > 1000
    assert figures.figure_scale([r for r in rows if r["robots"] == 5], tmp_path / "one", ["png"]) == []
