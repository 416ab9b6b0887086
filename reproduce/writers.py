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
from reproduce.provenance import platform_words, toml_text
from claims._titles import title

VOLATILE_START, VOLATILE_END = "<!-- volatile:start -->", "<!-- volatile:end -->"


def claims_json(records, params, provenance) -> str:
    doc = {"claims": [r.to_json() for r in records], "parameters": params.to_dict(),
           "provenance": provenance}
    return json.dumps(doc, indent=2, sort_keys=False, allow_nan=False) + "\n"


def _cell(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def findings_table(records, link: str = "report/report.md") -> str:
    """The README's generated block: the key findings, each linking its claim in the report,
    and the counts (the full table of every claim is the report's summary)."""
    counts = outline.lead(records)
    return "\n".join([*key_findings_md(records, link), "", counts + f" Every claim: [{link}]({link}).", ""])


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
                refs = ", ".join(f"[{unicode(title(r.id) or r.id)}]({link}#{r.id})" for r in rs)
                lines.append(f"- {section.title}: {refs}")
                continue
            for r in rs:
                lines.append(f"- [{unicode(title(r.id) or r.id)}]({link}#{r.id}) (`{r.id}`, "
                             f"{', '.join(r.equations)}): {unicode(outline.verdict_line(r), ids)}")
    findings = [r for r in outline.ordered(records) if r.kind.value == "finding"]
    if findings:
        lines += ["", "**The suite's findings (not claims of the paper)**", ""]
        lines += [f"- [{unicode(title(r.id) or r.id)}]({link}#{r.id}) {r.status.value}: "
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
    kind = "" if r.kind.value == "paper" else f" ({r.kind.value})"
    parts = [f'<a id="{r.id}"></a>', "", f"#### {unicode(title(r.id) or r.id)} · `{r.id}` "
             f"({', '.join(r.equations)}): {r.status.value}{kind}", "",
             f"**Verdict, {r.status.value}:** {unicode(outline.verdict_line(r), ids)}", "",
             f"- **Statement (the suite's reading of the paper):** {unicode(r.statement, ids)}"]
    grid = E.rule_grid(r)
    if grid:
        parts += _grid_md(grid)
    elif outline.printed_is_a_reference(r):
        parts.append(f"- **Printed in the paper:** no value: the claim is the step {unicode(r.printed)} itself")
    else:
        parts += _field("Printed in the paper", E.tree(r.printed), ids)
    parts += _field("Recomputed", E.tree(r.recomputed), ids)
    parts += _field("Evidence", E.evidence(r), ids)
    parts.append("- **Rerun:** " + "; ".join(f"`{c}`" for c in E.rerun(r)))
    if figures_of[r.id]:
        parts.append("- **Figures:** " + ", ".join(f"[{n}](#figure-{n})" for n in figures_of[r.id]))
    return parts + [""]


def claim_terminal(r, ids=()) -> str:
    """What `reproduce claim ID` prints above the record's JSON: the heading and the verdict
    line exactly as the report writes them (the same formatter and notation)."""
    name = title(r.id)
    return (f"{r.id} ({', '.join(r.equations)}): {r.status.value}"
            + (f" · {unicode(name)}" if name else "")
            + f"\nVerdict, {r.status.value}: {unicode(outline.verdict_line(r), ids)}")


def key_findings_md(records, link: str = "") -> list[str]:
    """The key findings as Markdown, grouped by the question they answer, each linking its claim."""
    out, role = [], None
    ids = [r.id for r in records]
    for k in outline.key_findings(records):
        if k.role != role:
            out += ([""] if role else []) + [f"**{k.role}**", ""]
            role = k.role
        out.append(f"- {unicode(k.text, ids)} ([`{k.id}`]({link}#{k.id}))")
    return out


def equation_index_md(records) -> list[str]:
    rows = ["| equation | claims |", "|---|---|"]
    for label, rs in outline.equation_index(records):
        shown = f"({label})" if label[0].isdigit() else label
        rows.append(f"| {shown} | " + (", ".join(f"[`{r.id}`](#{r.id}) {r.status.value}" for r in rs)
                                       or "*no claim*") + " |")
    return rows


def provenance_md(params, provenance) -> list[str]:
    """Provenance; the lines that change with the commit or the machine sit between the
    volatile markers (the committed report is compared to a fresh build without them)."""
    lock = provenance["lock"]
    match = {True: "installed versions match it", False: "installed versions differ from it: "
             + ", ".join(lock.get("mismatched", [])), None: "no lock file found"}[lock["installed_match"]]
    versions = f"Python {provenance['python']}, packages pinned by `{lock['file']}` ({match})"
    modified = {True: "yes", False: "no", None: "unknown"}[provenance["source_modified"]]
    rebuild = provenance.get("rebuild", [])
    return ["## Provenance", "", VOLATILE_START,
            f"Source commit `{provenance['source_commit']}` (modified since: {modified}); {versions}.",
            "", f"Floating-point platform: {platform_words(provenance)}.", "", "Rebuild this report:", "", "```sh", *rebuild, "```", VOLATILE_END, "",
            f"Parameters (sha256 of their canonical JSON `{provenance['parameters_sha256']}`):", "",
            "```toml", toml_text(params.to_dict()).rstrip(), "```", "",
            "Seeds: " + ", ".join(f"`{k}` = {v}" for k, v in provenance["seeds"].items()) + ".", ""]


def markdown(records, figures, params, provenance, title_text: str) -> str:
    ids = [r.id for r in records]
    figures_of, claims_of = outline.figure_links(records, figures)
    parts = [f"# {title_text}", "",
             "Every verdict below is computed by `reproduce all`; for each claim the paper's "
             "statement and printed value are shown beside what the suite recomputed, with the "
             "evidence and the command that reruns it. How to use the suite and audit a design: "
             "[the documentation](../docs/README.md).", "",
             "Contents: [key findings](#key-findings) · [summary](#summary) · "
             "[design summary](#design-summary) · [claims](#claims) · [equation index](#equations) · "
             "[figures](#figures) · [provenance](#provenance)", "",
             '<a id="key-findings"></a>', "", "## Key findings", "", *key_findings_md(records), "",
             '<a id="summary"></a>', "", "## Summary", "", summary_md(records), "",
             '<a id="design-summary"></a>', "", "## Design summary for these parameters", "",
             *design_table_md(records, params), "",
             '<a id="claims"></a>', "", "## Claims by section of the paper", ""]
    for section in outline.sections(records):
        parts += [f'<a id="{section.anchor}"></a>', "", f"### {unicode(section.title)}", ""]
        for r in section.records:
            parts += claim_md(r, figures_of, ids)
    parts += ['<a id="equations"></a>', "", "## Equation index", "",
              "Every equation of the paper and the claims that check it.", "", *equation_index_md(records), ""]
    if figures:
        parts += ['<a id="figures"></a>', "", "## Figures", ""]
        parts += [f"{i}. [{f.name}](#figure-{f.name})" for i, f in enumerate(figures, 1)] + [""]
        for f in figures:
            used = ", ".join(f"[`{c}`](#{c})" for c in claims_of[f.name]) or "none"
            parts += [f'<a id="figure-{f.name}"></a>', "", f"### {f.name}", "",
                      f"![{unicode(f.alt_text)}]({figure_href(f.name)})", "", unicode(f.caption), "",
                      f"Claims: {used}.", ""]
    parts += ['<a id="provenance"></a>', ""] + provenance_md(params, provenance)
    return "\n".join(parts)


# Units of the design summary. sigma is a time: (21) adds sigma^-r n1 e1 to y_t^(r) (m/s^r)
# with dimensionless gains n_i, and (34b) reads sigma e_bar' = A_pvc e_bar. So
# e_bar_i = sigma^(i-1) e_i is in metres for every i (e1 m, sigma e2 = s * m/s, ...), ||e_bar||,
# r and the attractor radius are in metres, V = sigma delta e_bar' P e_bar is in m^2 s and
# omega1, omega2 = sigma delta lambda are in seconds. (41) then needs theta in the units of
# e_bar, which the paper leaves implicit: N1 is in units of theta^2.
UNITS_NOTE = ("Units: σ is a time constant (s): (21) adds σ⁻ʳ n₁ e₁ to yₜ⁽ʳ⁾ with dimensionless "
              "gains nᵢ, and (34b) reads σ ē' = A_pvc ē. So ēᵢ = σⁱ⁻¹ eᵢ is in metres for every i "
              "(e₁ in m, σ e₂ in s·m/s, σ² e₃ in s²·m/s²), ‖ē‖ and r are norms in metres, "
              "V = σ δ ēᵀ P ē is in m²·s and ω₁, ω₂ in s; N₁ carries the units of θ², which (41) "
              "tacitly takes to be those of ē.")


def design_rows(records, params) -> tuple[list[tuple[str, str, str, str]], str, bool]:
    """The design summary as rows (group, quantity, value, unit), its verdict line and
    whether the guarantee applies."""
    from claims import _format as fmt
    s = design_summary(records, params)
    c, b, k = params.controller, s.bounds, s.constants
    rows = [("design", "gains n1, n2, n3", ", ".join(fmt.num(g) for g in c.gains), "–"),
            ("design", "sigma", fmt.num(c.sigma), "s"),
            ("design", "delta", f"{fmt.num(k['delta'])} ({k['delta_rule']})", "–")]
    for h in s.hypotheses:
        rows.append(("hypothesis", h["hypothesis"],
                     f"{'holds' if h['holds'] else 'FAILS'}, margin {fmt.num(h['margin'])}", "–"))
    if s.applies:
        rows += [("constant", "N1", fmt.num(k["N1"]), "θ²"), ("constant", "N2", fmt.num(k["N2"]), "–"),
                 ("constant", "omega1, omega2", f"{fmt.num(k['omega1'])}, {fmt.num(k['omega2'])}", "s"),
                 ("constant", "r = sqrt(N1/N2), radius of B_r (a norm of e_bar)", fmt.num(k["r_m"]), "m"),
                 ("constant", "alpha*(2r)", fmt.num(k["alpha_star_at_2r_per_s"]), "1/s"),
                 ("bound", "(47) ultimate |e1|", fmt.num(b["ultimate_e1_47_m"]), "m"),
                 ("bound", "(49) mean of e1^2", fmt.num(b["mean_square_e1_49_m2"]), "m²"),
                 ("bound", "(50) attractor radius in ||e_bar||", fmt.num(b["attractor_50_radius_m"]), "m")]
    cert, sim = s.regions["certified"], s.regions["simulated"]
    if cert.get("available"):
        rows.append(("region", "certified level starts e1(0)",
                     fmt.union([cert["depth_interval_m"]]) if cert.get("depth_interval_m") else "none", "m"))
    if sim.get("depth_interval_m"):
        rows.append(("region", "simulated level starts e1(0)", fmt.union([sim["depth_interval_m"]]), "m"))
    elif sim.get("depth_upper_m") is not None:
        rows.append(("region", "linear (34b): level starts e1(0) below", fmt.num(sim["depth_upper_m"]), "m"))
    if s.practical:
        rows.append(("practice", "peak stern-plane command, Fig. 5 run",
                     fmt.num(s.practical.get("fig5_peak_deg")), "°"))
    return [(g, unicode(q), v, u) for g, q, v, u in rows], unicode(s.verdict), s.applies


def design_table_md(records, params) -> list[str]:
    rows, verdict, _ = design_rows(records, params)
    out = ["| | quantity | value | unit |", "|---|---|---|---|"]
    out += [f"| {g} | {_cell(q)} | {_cell(v)} | {u} |" for g, q, v, u in rows]
    return out + ["", f"**Verdict:** {verdict}", "", UNITS_NOTE]
