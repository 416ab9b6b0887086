"""Render the claim records as claims.json and Markdown (report.md, the README's table).

The HTML page is `reproduce.page`; both follow the reading order of `reproduce.outline`
and write mathematics through `reproduce.notation`.
"""
from __future__ import annotations

import json

from reproduce import evidence as E
from reproduce import outline
from reproduce.notation import unicode
from reproduce.paths import figure_href
from reproduce.summary import design_summary
from reproduce.provenance import toml_text

VOLATILE_START, VOLATILE_END = "<!-- volatile:start -->", "<!-- volatile:end -->"


def claims_json(records, params, provenance) -> str:
    doc = {"claims": [r.to_json() for r in records], "parameters": params.to_dict(),
           "provenance": provenance}
    return json.dumps(doc, indent=2, sort_keys=False, allow_nan=False) + "\n"


def _cell(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def findings_table(records, link: str = "report/report.md") -> str:
    """Every claim in the report's order, one row each (README)."""
    ids = [r.id for r in records]
    rows = ["| claim | equations | status | finding |", "|---|---|---|---|"]
    for r in outline.ordered(records):
        rows.append(f"| [`{r.id}`]({link}#{r.id}) | {', '.join(r.equations)} | **{r.status.value}** "
                    f"| {_cell(unicode(r.finding, ids))} |")
    return "\n".join(rows)


def summary_md(records, link: str = "") -> str:
    """Counts by status for each kind, then the paper's claims by verdict, grouped by
    section, each with its one-line reason and a link to the claim."""
    ids = [r.id for r in records]
    counts = outline.counts(records)
    lines = [outline.lead(records), "",
             "| status | " + " | ".join(name for _, name in outline.KINDS_SHORT) + " |",
             "|---|" + "---:|" * len(outline.KINDS_SHORT)]
    for s in outline.STATUSES:
        lines.append(f"| {s} | " + " | ".join(str(counts[kind][s]) for kind, _ in outline.KINDS_SHORT) + " |")
    for status, heading, groups in outline.summary_groups(records):
        lines += ["", f"**{heading}**", ""]
        for section, rs in groups:
            if status == "holds":
                refs = ", ".join(f"[`{r.id}`]({link}#{r.id})" for r in rs)
                lines.append(f"- {section.title}: {refs}")
                continue
            for r in rs:
                lines.append(f"- [`{r.id}`]({link}#{r.id}) ({', '.join(r.equations)}): "
                             f"{unicode(r.finding, ids)}")
    findings = [r for r in outline.ordered(records) if r.kind.value == "finding"]
    if findings:
        lines += ["", "**The suite's findings (not claims of the paper)**", ""]
        lines += [f"- [`{r.id}`]({link}#{r.id}) {r.status.value}: "
                  f"{unicode(r.finding, ids)}" for r in findings]
    return "\n".join(lines)


def _md_node(node, ids, indent: int = 0) -> list[str]:
    """A value as Markdown: scalars inline, fields as nested bullets."""
    pad = "  " * indent
    if isinstance(node, (E.Text, E.Summary)):
        return [unicode(node.text, ids)]
    if isinstance(node, E.Matrix):
        return ["[" + "; ".join(" ".join(unicode(c) for c in row) for row in node.rows) + "]"]
    if isinstance(node, E.Table):
        out = [""]
        for row in node.rows:
            out.append(f"{pad}  - " + ", ".join(f"{unicode(c)} = {unicode(v, ids)}"
                                                 for c, v in zip(node.columns, row) if v != ""))
        if node.more:
            out.append(f"{pad}  - … {node.more} more in claims.json")
        return out
    if isinstance(node, E.Items):
        out = [""]
        for item in node.items:
            body = _md_node(item, ids, indent + 1)
            out.append(f"{pad}  - {body[0]}")
            out += body[1:]
        if node.more:
            out.append(f"{pad}  - … {node.more} more in claims.json")
        return out
    out = [""]
    for key, value in node.items:
        body = _md_node(value, ids, indent + 1)
        out.append(f"{pad}  - {unicode(key)}: {body[0]}".rstrip())
        out += body[1:]
    return out


def _field(name: str, node, ids) -> list[str]:
    body = _md_node(node, ids)
    return [f"- **{name}:** {body[0]}".rstrip(), *body[1:]]


def _grid_md(grid: E.Grid) -> list[str]:
    out = ["| de/dt \\ e | " + " | ".join(grid.terms) + " |", "|---|" + "---|" * len(grid.terms)]
    for i, row in enumerate(grid.cells):
        cells = [f"*{c} (lost)*" if grid.lost == (i, j) else c for j, c in enumerate(row)]
        out.append(f"| **{grid.terms[i]}** | " + " | ".join(cells) + " |")
    return ["- **Printed (Table 1):**", "", grid.note, "", *out, ""]


def claim_md(r, figures_of, ids) -> list[str]:
    parts = [f'<a id="{r.id}"></a>', "", f"#### `{r.id}` ({', '.join(r.equations)}): "
             f"{r.status.value}{'' if r.kind.value == 'paper' else f' ({r.kind.value})'}", "",
             f"**Verdict: {r.status.value}.** {unicode(r.finding, ids)}", "",
             f"- **The paper says:** {unicode(r.statement, ids)}"]
    grid = E.rule_grid(r)
    parts += _grid_md(grid) if grid else _field("Printed", E.tree(r.printed), ids)
    parts += _field("Recomputed", E.tree(r.recomputed), ids)
    parts += _field("Evidence", E.evidence(r), ids)
    parts.append("- **Rerun:** " + "; ".join(f"`{c}`" for c in E.rerun(r)))
    if figures_of[r.id]:
        parts.append("- **Figures:** " + ", ".join(f"[{n}](#figure-{n})" for n in figures_of[r.id]))
    return parts + [""]


def provenance_md(params, provenance) -> list[str]:
    """Provenance; the lines that change with the commit or the machine sit between the
    volatile markers (the committed report is compared to a fresh build without them)."""
    versions = ", ".join(f"{k} {v}" for k, v in provenance["packages"].items())
    modified = {True: "yes", False: "no", None: "unknown"}[provenance["source_modified"]]
    rebuild = provenance.get("rebuild", [])
    return ["## Provenance", "", VOLATILE_START,
            f"Source commit `{provenance['source_commit']}` (modified since: {modified}); {versions}.",
            "", "Rebuild this report:", "", "```sh", *rebuild, "```", VOLATILE_END, "",
            f"Parameters (sha256 of their canonical JSON `{provenance['parameters_sha256']}`):", "",
            "```toml", toml_text(params.to_dict()).rstrip(), "```", "",
            "Seeds: " + ", ".join(f"`{k}` = {v}" for k, v in provenance["seeds"].items()) + ".", ""]


def markdown(records, figures, params, provenance, title: str) -> str:
    ids = [r.id for r in records]
    figures_of, claims_of = outline.figure_links(records, figures)
    parts = [f"# {title}", "",
             "Every verdict below is computed by `reproduce all`; for each claim the paper's "
             "statement and printed value are shown beside what the suite recomputed, with the "
             "evidence and the command that reruns it.", "", "## Summary", "",
             summary_md(records), "", "### Design summary for these parameters", "",
             "```text", design_summary(records, params).to_text(), "```", "",
             "## Claims by section of the paper", ""]
    for section in outline.sections(records):
        parts += [f'<a id="{section.anchor}"></a>', "", f"### {unicode(section.title)}", ""]
        for r in section.records:
            parts += claim_md(r, figures_of, ids)
    if figures:
        parts += ["## Figures", ""]
        for f in figures:
            used = ", ".join(f"[`{c}`](#{c})" for c in claims_of[f.name]) or "none"
            parts += [f'<a id="figure-{f.name}"></a>', "", f"### {f.name}", "",
                      f"![{unicode(f.alt_text)}]({figure_href(f.name)})", "", unicode(f.caption), "",
                      f"Claims: {used}.", ""]
    parts += provenance_md(params, provenance)
    return "\n".join(parts)
