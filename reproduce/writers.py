"""Render the claim records as claims.json, Markdown and HTML."""
from __future__ import annotations

import html
import json

from claims import Status

STATUS_ORDER = [s.value for s in Status]


def claims_json(records, params, provenance) -> str:
    doc = {"claims": [r.to_json() for r in records], "parameters": params.to_dict(),
           "provenance": provenance}
    return json.dumps(doc, indent=2, sort_keys=False, allow_nan=False) + "\n"


def summary(records) -> dict[str, int]:
    counts = {s: 0 for s in STATUS_ORDER}
    for r in records:
        counts[r.status.value] += 1
    return counts


def _cell(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def findings_table(records) -> str:
    rows = ["| claim | equations | status | finding |", "|---|---|---|---|"]
    for r in records:
        rows.append(f"| `{r.id}` | {', '.join(r.equations)} | **{r.status.value}** | {_cell(r.finding)} |")
    return "\n".join(rows)


def markdown(records, figures, params, provenance, title: str) -> str:
    counts = summary(records)
    parts = [f"# {title}", "",
             "Every verdict below is computed by `reproduce all`; the paper's printed values are "
             "shown beside what the suite recomputed. Statuses: " +
             ", ".join(f"{k}: {v}" for k, v in counts.items()) + ".", "",
             f"Parameters sha256 `{provenance['parameters_sha256']}`; source commit "
             f"`{provenance['source_commit']}`.", "", "## Findings", "", findings_table(records), ""]
    if figures:
        parts += ["## Figures", ""]
        for f in figures:
            parts += [f"### {f.name}", "", f"![{f.name}](figures/{f.name}.png)", "", f.caption, ""]
    parts += ["## Evidence", ""]
    for r in records:
        parts += [f"### `{r.id}` ({', '.join(r.equations)}): {r.status.value}", "", r.statement, "",
                  "```json", json.dumps({"printed": r.printed, "recomputed": r.recomputed,
                                         "evidence": r.evidence}, indent=2, allow_nan=False), "```", ""]
    return "\n".join(parts)


def index_html(records, figures, provenance, title: str) -> str:
    esc = html.escape
    rows = "\n".join(
        f"<tr class='{r.status.value}'><td><code>{esc(r.id)}</code></td><td>{esc(', '.join(r.equations))}</td>"
        f"<td><b>{r.status.value}</b></td><td>{esc(r.finding)}<details><summary>evidence</summary>"
        f"<pre>{esc(json.dumps({'statement': r.statement, 'printed': r.printed, 'recomputed': r.recomputed, 'evidence': r.evidence}, indent=2))}</pre>"
        f"</details></td></tr>" for r in records)
    figs = "\n".join(f"<figure><img src='figures/{esc(f.name)}.png' alt='{esc(f.name)}'>"
                     f"<figcaption><b>{esc(f.name)}</b>: {esc(f.caption)}</figcaption></figure>" for f in figures)
    style = ("body{font-family:sans-serif;max-width:1200px;margin:auto}td{vertical-align:top;padding:4px}"
             "tr.holds td:nth-child(3){color:#060}tr.refuted td:nth-child(3){color:#a00}"
             "tr.corrected td:nth-child(3){color:#a60}tr.conditional td:nth-child(3){color:#06a}"
             "tr.inconclusive td:nth-child(3){color:#666}img{max-width:100%}pre{white-space:pre-wrap}")
    return (f"<!doctype html><html><head><meta charset='utf-8'><title>{esc(title)}</title>"
            f"<style>{style}</style></head><body><h1>{esc(title)}</h1>"
            f"<p>{esc(', '.join(f'{k}: {v}' for k, v in summary(records).items()))}. Parameters sha256 "
            f"<code>{esc(provenance['parameters_sha256'])}</code>.</p>"
            f"<table><tr><th>claim</th><th>equations</th><th>status</th><th>finding</th></tr>{rows}</table>"
            f"<h2>Figures</h2>{figs}</body></html>\n")
