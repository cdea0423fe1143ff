"""The validation report: Tables 5.1–5.4 recomputed, with figures, as one HTML page.

:func:`write_report` writes ``report.html`` (self-contained: every figure is
embedded as a base64 PNG) and the same figures as PNG files under ``figures/``.
Figures are drawn with matplotlib's Agg backend, so no display is needed:

- ``pct_cor_by_participant.png``: % Cor per participant for IP and RMP,
  recomputed (bars) and printed (dots), with Langlois et al. 2009 as a line;
- ``timeline_<run>.png``: for each run with an MII, observed against RMP and IP
  predicted times, each observation with its agreement window.
"""

from __future__ import annotations

import base64
import html
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import pandas as pd

from rmp_pin.atomic import atomic_path

from .scoring import DEFAULT_WINDOW_S, check_window
from .sea_trial import TABLE_PARTICIPANTS, load_miis, load_runs, score_sea_trial
from .thesis_tables import (
    MODEL_NAMES,
    PARTICIPANT_COLUMNS,
    PARTICIPANT_TABLES,
    SHARE_HEADERS,
    TITLES,
    compare_tables,
    compare_with_langlois,
    format_value,
    load_printed_tables,
)

REPORT_OWNER = "report"
"""Owner of the report's files in its folder's manifest (:mod:`rmp_pin.atomic`)."""

#: Size of every figure [px]; the tests check it.
BAR_CHART_SIZE_PX = (800, 400)
TIMELINE_SIZE_PX = (800, 180)
DPI = 100

COLORS = {"observed": "black", "rmp": "tab:blue", "ip": "tab:orange"}


def figure_file_name(run_id: str) -> str:
    """File name of the timeline of a run: ``"Q3-19:08"`` gives ``"timeline_Q3-1908.png"``."""
    return f"timeline_{run_id.replace(':', '')}.png"


def _new_figure(size_px: tuple[int, int]):
    return plt.figure(figsize=(size_px[0] / DPI, size_px[1] / DPI), dpi=DPI)


def _save(figure, path: Path) -> None:
    figure.savefig(path, dpi=DPI)
    plt.close(figure)


def draw_pct_cor_chart(path: Path, window_s: float = DEFAULT_WINDOW_S) -> None:
    """Draw % Cor per participant for IP and RMP with the Langlois 2009 figure as a line."""
    printed = load_printed_tables()
    langlois = printed.loc[(printed["table"] == "5.4") & (printed["column"] == "pct_cor")]
    participants = list(TABLE_PARTICIPANTS)
    figure = _new_figure(BAR_CHART_SIZE_PX)
    axes = figure.add_subplot()
    width = 0.38
    for offset, (table, model) in zip(
        (-width / 2, width / 2), PARTICIPANT_TABLES.items(), strict=True
    ):
        scores = score_sea_trial(model, window_s=window_s)["pct_cor"]
        shown = printed.loc[(printed["table"] == table) & (printed["column"] == "pct_cor")]
        shown = shown.set_index("row")["value"].reindex(participants)
        x = [i + offset for i in range(len(participants))]
        axes.bar(
            x,
            scores.fillna(0.0),
            width,
            color=COLORS[model],
            label=f"{MODEL_NAMES[model]} recomputed",
        )
        axes.plot(
            x,
            shown,
            "o",
            color="black",
            markerfacecolor="white",
            markersize=5,
            label="printed (Tables 5.1, 5.2)" if model == "rmp" else None,
        )
    axes.axhline(
        float(langlois["value"].iloc[0]),
        color="tab:red",
        linestyle="--",
        label="Langlois et al. 2009 (41.0%)",
    )
    axes.set_xticks(range(len(participants)), participants)
    axes.set_ylabel("% Cor")
    axes.set_ylim(0, 105)
    axes.set_title(f"MIIs correctly predicted per participant (window {window_s:g} s)")
    axes.legend(loc="upper left", fontsize=8, ncols=2)
    figure.tight_layout()
    _save(figure, path)


def draw_timeline(path: Path, run_id: str, window_s: float = DEFAULT_WINDOW_S) -> None:
    """Draw one run: observed MIIs with their windows, and RMP and IP predictions."""
    miis = load_miis()
    miis = miis.loc[miis["run_id"] == run_id]
    figure = _new_figure(TIMELINE_SIZE_PX)
    axes = figure.add_subplot()
    lanes = {"observed": 2, "rmp": 1, "ip": 0}
    for time_s in miis.loc[miis["source"] == "observed", "time_s"]:
        axes.axvspan(time_s - window_s, time_s + window_s, color="0.85", zorder=0)
    for source, lane in lanes.items():
        times = miis.loc[miis["source"] == source, "time_s"]
        axes.plot(
            times, [lane] * len(times), "|", markersize=14, markeredgewidth=2, color=COLORS[source]
        )
    axes.set_yticks(list(lanes.values()), ["Observed", "RMP", "IP"])
    axes.set_ylim(-0.7, 2.7)
    axes.set_xlim(0, max(305.0, float(miis["time_s"].max()) + 5.0))
    axes.set_xlabel("time since run start [s]")
    axes.set_title(f"Run {run_id}", fontsize=9)
    figure.tight_layout()
    _save(figure, path)


def _image(path: Path, alt: str) -> str:
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    return f'<img src="data:image/png;base64,{data}" alt="{html.escape(alt)}">'


def _html_comparison(
    cells: pd.DataFrame, rows: list[str], columns: dict, row_header: str, label=lambda row: row
) -> str:
    head = "".join(f"<th>{html.escape(h)}</th>" for h in [row_header, *columns.values()])
    body = []
    for row in rows:
        row_cells = cells.loc[cells["row"] == row].set_index("column")
        tds = []
        for column in columns:
            cell = row_cells.loc[column]
            if cell["agrees"]:
                tds.append(f"<td>{html.escape(cell['printed'])}</td>")
            else:
                tds.append(
                    f'<td class="diff" title="{html.escape(cell["explanation"])}">'
                    f"{html.escape(cell['printed'])} → {html.escape(cell['recomputed_text'])}</td>"
                )
        body.append(f"<tr><th>{html.escape(label(row))}</th>{''.join(tds)}</tr>")
    notes = []
    for cell in cells.loc[~cells["agrees"]].itertuples(index=False):
        notes.append(
            f"<li><b>{html.escape(label(cell.row))} {html.escape(columns[cell.column])}</b> "
            f"{html.escape(cell.printed)} → {html.escape(cell.recomputed_text)}: "
            f"{html.escape(cell.explanation)}</li>"
        )
    table = f"<table><tr>{head}</tr>{''.join(body)}</table>"
    return table + (f"<ol>{''.join(notes)}</ol>" if notes else "<p>Every cell reproduced.</p>")


def _html_scores(scores: pd.DataFrame) -> str:
    shown = scores.copy()
    for column in ("pct_cor", "pct_fp", "pct_fn"):
        shown[column] = [format_value("pct_cor", v) for v in shown[column]]
    return shown.to_html(border=0)


STYLE = """
body { font-family: sans-serif; max-width: 60em; margin: 2em auto; line-height: 1.4; }
table { border-collapse: collapse; margin: 1em 0; }
th, td { border: 1px solid #bbb; padding: 0.2em 0.6em; text-align: right; }
td.diff { background: #fde2cf; }
img { display: block; margin: 0.5em 0; }
"""


def write_report(directory: str | os.PathLike[str], window_s: float = DEFAULT_WINDOW_S) -> Path:
    """Write ``report.html`` and ``figures/`` to ``directory``; return the HTML path.

    Nothing is left half-written: the report is built in a temporary folder and
    moved into ``directory`` only once complete. ``directory`` must be new, empty or a
    previous report; only the report's own files are replaced (:mod:`rmp_pin.atomic`).
    """
    window_s = check_window(window_s)
    target = Path(directory)
    comparison = compare_tables(window_s)
    langlois = compare_with_langlois(window_s)
    miis = load_miis()
    runs_with_miis = [r for r in load_runs()["run_id"] if (miis["run_id"] == r).any()]
    with atomic_path(target, owner=REPORT_OWNER) as folder:
        figures = folder / "figures"
        figures.mkdir(parents=True)
        chart = figures / "pct_cor_by_participant.png"
        draw_pct_cor_chart(chart, window_s)
        timelines = []
        for run_id in runs_with_miis:
            path = figures / figure_file_name(run_id)
            draw_timeline(path, run_id, window_s)
            timelines.append(_image(path, f"Run {run_id}"))
        sections = [
            "<h1>rmp-pin: validation against the 2012 sea trial</h1>",
            f"<p>Tables 5.1–5.4 of the thesis recomputed from the MII times of Appendix C, with "
            f"an agreement window of {window_s:g} s (Thesis §5.5). Cells that differ read "
            "<i>printed → recomputed</i> and are explained below each table. The reading of "
            "rows whose columns the thesis text does not give is in "
            "<code>validation/data/AMBIGUITIES.md</code>.</p>",
        ]
        for table in PARTICIPANT_TABLES:
            cells = comparison.loc[comparison["table"] == table]
            sections.append(f"<h2>Table {table}: {html.escape(TITLES[table])}</h2>")
            sections.append(
                _html_comparison(
                    cells, [*TABLE_PARTICIPANTS, "Total"], PARTICIPANT_COLUMNS, "Par ID"
                )
            )
        cells = comparison.loc[comparison["table"] == "5.3"]
        cells = cells.assign(row=cells["model"])
        sections.append(f"<h2>Table 5.3: {html.escape(TITLES['5.3'])}</h2>")
        sections.append(
            _html_comparison(
                cells,
                list(PARTICIPANT_TABLES.values()),
                SHARE_HEADERS,
                "Model",
                lambda m: MODEL_NAMES[m],
            )
        )
        sections.append(f"<h2>Table 5.4: {html.escape(TITLES['5.4'])}</h2>")
        shown = langlois.assign(model=[MODEL_NAMES[m] for m in langlois["model"]])
        sections.append(shown.to_html(index=False, border=0, float_format=lambda v: f"{v:.1f}"))
        sections.append("<h2>% Cor per participant</h2>")
        sections.append(_image(chart, "% Cor per participant"))
        sections.append("<h2>Scores per stance (recomputed)</h2>")
        for model in PARTICIPANT_TABLES.values():
            sections.append(f"<h3>{MODEL_NAMES[model]}</h3>")
            sections.append(_html_scores(score_sea_trial(model, window_s, by="stance")))
        sections.append("<h2>Timelines of the runs with an MII</h2>")
        sections.append(
            "<p>Observed MIIs (black) with their agreement window (grey), RMP (blue) and IP "
            "(orange) predictions.</p>"
        )
        sections.extend(timelines)
        page = (
            '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
            f"<title>rmp-pin validation</title><style>{STYLE}</style></head>"
            f"<body>{''.join(sections)}</body></html>\n"
        )
        (folder / "report.html").write_text(page, encoding="utf-8")
    return target / "report.html"
