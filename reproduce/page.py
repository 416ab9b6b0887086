"""report/index.html: one self-contained page (inline style and a few lines of script).

Reading order: the summary (verdict counts by kind, the paper's claims by verdict with
their one-line reasons), the claims by section of the paper (one anchor per claim id),
the figures (one anchor `figure-NAME` each, linked both ways with their claims), and the
provenance. The status filter is revealed by its script; without script the page is
complete and the filter stays hidden.
"""
from __future__ import annotations

import html

from reproduce import evidence as E
from reproduce import notation, outline
from reproduce.figures._style import PHONE_BREAK
from reproduce.paths import figure_href, narrow_name
from reproduce.provenance import platform_words, toml_text
from claims._titles import title

DOCS = "../docs/README.md"   # the documentation, relative to report/

esc = html.escape
MARK = {"holds": "✓", "refuted": "✗", "corrected": "✎", "conditional": "◐", "inconclusive": "?"}

STYLE = """
:root{--fg:#1a1a1a;--muted:#555;--rule:#ccc;--bg2:#f5f5f2}
*{box-sizing:border-box}
body{font:16px/1.5 system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;color:var(--fg);
 max-width:70rem;margin:0 auto;padding:0 1rem 4rem}
h1{font-size:1.6rem;line-height:1.25}h2{margin-top:2.5rem;border-bottom:2px solid var(--rule)}
h3{margin-top:2rem}h4{margin:0 0 .4rem;font-size:1.05rem}
a{color:#0b5394}code,pre,.finding,dd,li,figcaption{overflow-wrap:anywhere}
td,th,td code,th code{overflow-wrap:break-word}
code{font-size:.92em;background:var(--bg2);padding:0 .2em;border-radius:3px}
pre{white-space:pre-wrap;background:var(--bg2);padding:.6rem;border-radius:4px;font-size:.85rem}
nav>ol{columns:2 18rem}nav ol ol{columns:auto}nav li{margin:.15rem 0;break-inside:avoid}
.scroll{overflow-x:auto;max-width:100%}
table{border-collapse:collapse;margin:.5rem 0}caption{text-align:left;font-weight:600;padding:.2rem 0}
th,td{border:1px solid var(--rule);padding:.25rem .5rem;vertical-align:top;text-align:left}
thead th{background:var(--bg2)}
table.matrix td{border:0;padding:.1rem .6rem;text-align:right;font-variant-numeric:tabular-nums}
table.matrix{border-left:2px solid var(--fg);border-right:2px solid var(--fg)}
table.counts td{text-align:right}table.grid td{text-align:center;min-width:2.6rem}td.lost{outline:3px dashed #D55E00;outline-offset:-4px;font-style:italic}
.status{display:inline-block;font-weight:700;border:2px solid;border-radius:1em;padding:0 .55em;
 font-size:.9rem;white-space:nowrap}
.holds{color:#1b6b3a}.refuted{color:#a4001d}.corrected{color:#8a4b00}.conditional{color:#004f8a}
.inconclusive{color:#555}
.kind{font-size:.85rem;color:var(--muted);border:1px dashed var(--muted);border-radius:1em;padding:0 .5em}
article.claim{border-top:1px solid var(--rule);padding:1rem 0}
article.claim>dl>dt{font-weight:600;margin-top:.5rem}article.claim>dl>dd{margin-left:0}
dl.ev{margin:.2rem 0 .2rem .8rem}dl.ev dt{font-style:italic;color:var(--muted)}dl.ev dd{margin:0 0 .3rem 1rem}
details>summary{cursor:pointer;font-weight:600}
figure{margin:1.5rem 0;border-top:1px solid var(--rule);padding-top:1rem}
figure img{width:auto;max-width:100%;height:auto;display:block}
.key li{margin:.5rem 0}.key h3{font-size:1.05rem;margin:1rem 0 .2rem}
.top{font-size:.85rem;text-align:right;margin:.5rem 0}
#search-box{width:100%;max-width:30rem;font:inherit;padding:.3rem .5rem;margin:.3rem 0}
.title-id{font-weight:400;font-size:.9rem;color:var(--muted)}
table.design td:nth-child(3){font-variant-numeric:tabular-nums}
table.eqindex td:first-child{white-space:nowrap}
@media (min-width:40rem){dl.ev{display:grid;grid-template-columns:minmax(6rem,max-content) 1fr;gap:0 1rem}
 dl.ev dd{margin:0}}
#status-filter{border:1px solid var(--rule);border-radius:4px;margin:1rem 0}
#status-filter label{margin-right:1rem;white-space:nowrap}
[hidden]{display:none!important}
.summary li{margin:.3rem 0}
@media (max-width:40rem){body{padding:0 .6rem 3rem;font-size:15px}th,td{padding:.2rem .3rem}
 .status{font-size:.8rem;padding:0 .4em}h1{font-size:1.35rem}}
"""

SCRIPT = """
(function(){var f=document.getElementById('status-filter');if(!f)return;f.hidden=false;
var n=document.getElementById('filter-count'),q=document.getElementById('search-box');
var all=document.querySelectorAll('article.claim');
function apply(){var on={},shown=0,words=q.value.toLowerCase().split(/\\s+/).filter(Boolean);
f.querySelectorAll('input[type=checkbox]').forEach(function(i){on[i.value]=i.checked});
all.forEach(function(a){var t=a.textContent.toLowerCase();
a.hidden=!on[a.dataset.status]||!words.every(function(w){return t.indexOf(w)>=0});
if(!a.hidden)shown++});
n.textContent=shown+' of '+all.length+' claims shown';}
function reveal(id){var a=document.getElementById(id);if(!a||!a.hidden)return;
f.querySelectorAll('input[type=checkbox]').forEach(function(i){i.checked=true});q.value='';apply();
a.scrollIntoView();}
f.addEventListener('change',apply);q.addEventListener('input',apply);
document.addEventListener('click',function(e){var l=e.target.closest&&e.target.closest('a[href^="#"]');
if(l)reveal(decodeURIComponent(l.getAttribute('href').slice(1)));});
window.addEventListener('hashchange',function(){reveal(decodeURIComponent(location.hash.slice(1)))});
apply();})();
"""


def _m(text, ids) -> str:
    return notation.html(text, ids)


def _status(status: str) -> str:
    return f"<span class='status {status}'>{MARK[status]} {status}</span>"


def _node(node, ids, caption: str = "") -> str:
    if isinstance(node, E.Text):
        return _m(node.text, ids)
    if isinstance(node, E.Summary):
        return f"<span class='summary-of-array'>{_m(node.text, ids)}</span>"
    if isinstance(node, E.Matrix):
        rows = "".join("<tr>" + "".join(f"<td>{_m(c, ())}</td>" for c in row) + "</tr>"
                       for row in node.rows)
        return f"<div class='scroll'><table class='matrix' aria-label='{esc(caption or 'matrix')}'>" \
               f"<tbody>{rows}</tbody></table></div>"
    if isinstance(node, E.Table):
        head = "".join(f"<th scope='col'>{_m(c, ())}</th>" for c in node.columns)
        body = "".join("<tr>" + "".join(f"<td>{_m(v, ids)}</td>" for v in row) + "</tr>"
                       for row in node.rows)
        more = f"<p>… {node.more} more rows in claims.json</p>" if node.more else ""
        return (f"<div class='scroll'><table><caption>{esc(caption)}</caption><thead><tr>{head}</tr>"
                f"</thead><tbody>{body}</tbody></table></div>{more}")
    if isinstance(node, E.Items):
        more = f"<li>… {node.more} more in claims.json</li>" if node.more else ""
        return "<ol>" + "".join(f"<li>{_node(i, ids, caption)}</li>" for i in node.items) + more + "</ol>"
    return "<dl class='ev'>" + "".join(f"<dt>{_m(k, ())}</dt><dd>{_node(v, ids, k)}</dd>"
                                       for k, v in node.items) + "</dl>"


def _grid(grid: E.Grid) -> str:
    head = "".join(f"<th scope='col'>{t}</th>" for t in grid.terms)
    rows = []
    for i, row in enumerate(grid.cells):
        cells = "".join(f"<td class='lost'>{c}<br><small>(lost)</small></td>" if grid.lost == (i, j)
                        else f"<td>{c}</td>" for j, c in enumerate(row))
        rows.append(f"<tr><th scope='row'>{grid.terms[i]}</th>{cells}</tr>")
    return (f"<div class='scroll'><table class='grid'><caption>Table 1 as printed, u<sub>fuzzy</sub> "
            f"by de/dt (rows) and e (columns)</caption><thead><tr><th scope='col'>de/dt \\ e</th>"
            f"{head}</tr></thead><tbody>{''.join(rows)}</tbody></table></div><p>{esc(grid.note)}</p>")


def _evidence_label(fields) -> str:
    """The evidence disclosure named by what it holds: its first labels."""
    names = [k for k, _ in fields.items]
    if not names:
        return "evidence: none beyond the verdict"
    shown = ", ".join(notation.unicode(n) for n in names[:4])
    return f"evidence: {shown}" + (f" and {len(names) - 4} more" if len(names) > 4 else "")


def _printed(r, ids) -> str:
    grid = E.rule_grid(r)
    if grid:
        return _grid(grid)
    if outline.printed_is_a_reference(r):
        return f"no value: the claim is the step {esc(r.printed)} itself"
    return _node(E.tree(r.printed), ids, "printed")


def _claim(r, figures_of, ids) -> str:
    kind = "" if r.kind.value == "paper" else \
        f" <span class='kind'>{'suite finding, not a claim of the paper' if r.kind.value == 'finding' else 'other system'}</span>"
    figs = ", ".join(f"<a href='#figure-{esc(n)}'>{esc(n)}</a>" for n in figures_of[r.id])
    reruns = "<br>".join(f"<code>{esc(c)}</code>" for c in E.rerun(r))
    ev = E.evidence(r)
    name = title(r.id) or r.id
    return (f"<article class='claim' id='{esc(r.id)}' data-status='{r.status.value}'>"
            f"<h4>{_m(name, ())} <span class='title-id'><code>{esc(r.id)}</code> "
            f"({esc(', '.join(r.equations))})</span> {_status(r.status.value)}{kind}</h4>"
            f"<p class='finding'><b>Verdict, {r.status.value}:</b> {_m(outline.verdict_line(r), ids)}</p><dl>"
            f"<dt>Statement (the suite's reading of the paper)</dt><dd>{_m(r.statement, ids)}</dd>"
            f"<dt>Printed in the paper</dt><dd>{_printed(r, ids)}</dd>"
            f"<dt>Recomputed</dt><dd>{_node(E.tree(r.recomputed), ids, 'recomputed')}</dd>"
            f"<dt>Evidence</dt><dd><details><summary>{esc(_evidence_label(ev))}</summary>"
            f"{_node(ev, ids)}</details></dd>"
            f"<dt>Rerun</dt><dd>{reruns}</dd>"
            + (f"<dt>Figures</dt><dd>{figs}</dd>" if figs else "") + "</dl></article>")


def _link(r) -> str:
    return f"<a href='#{esc(r.id)}'>{_m(title(r.id) or r.id, ())}</a>"


def _key_findings(records, ids) -> str:
    keys = outline.key_findings(records)
    if not keys:
        return ""
    out, role = [], None
    for k in keys:
        if k.role != role:
            out.append(("</ul>" if role else "") + f"<h3>{esc(k.role)}</h3><ul class='key'>")
            role = k.role
        out.append(f"<li>{_m(k.text, ids)} <a href='#{esc(k.id)}'>(claim <code>{esc(k.id)}</code>)</a></li>")
    return ("<section id='key-findings' aria-labelledby='key-findings-h'><h2 id='key-findings-h'>"
            "Key findings</h2>" + "".join(out) + "</ul>" + _top() + "</section>")


def _top() -> str:
    return "<p class='top'><a href='#top'>Back to top</a></p>"


def _counts(records) -> str:
    counts = outline.counts(records)
    head = "".join(f"<th scope='col'>{esc(name)}</th>" for _, name in outline.KINDS_SHORT)
    rows = "".join(f"<tr><th scope='row'>{_status(s)}</th>"
                   + "".join(f"<td>{counts[kind][s]}</td>" for kind, _ in outline.KINDS_SHORT) + "</tr>"
                   for s in outline.STATUSES)
    return (f"<p>{esc(outline.lead(records))}</p><div class='scroll'><table class='counts'><caption>"
            f"Verdicts by status, kept apart for each kind of record</caption><thead><tr>"
            f"<th scope='col'>status</th>{head}</tr></thead><tbody>{rows}</tbody></table></div>")


def _summary_lists(records, ids) -> str:
    out = []
    for status, heading, groups in outline.summary_groups(records):
        items = []
        for section, rs in groups:
            if status == "holds":
                items.append(f"<li>{_m(section.title, ())}: {', '.join(_link(r) for r in rs)}</li>")
            else:
                items += [f"<li>{_link(r)} <span class='title-id'>({esc(', '.join(r.equations))})</span>: "
                          f"{_m(outline.verdict_line(r), ids)}</li>" for r in rs]
        out.append(f"<h3>{_status(status)} {esc(heading)}</h3><ul class='summary'>{''.join(items)}</ul>")
    findings = [r for r in outline.ordered(records) if r.kind.value == "finding"]
    if findings:
        out.append("<h3>The suite's findings (not claims of the paper)</h3><ul class='summary'>"
                   + "".join(f"<li>{_link(r)} {_status(r.status.value)}: {_m(r.finding, ids)}</li>"
                             for r in findings) + "</ul>")
    return "".join(out)


def _design_summary_section(records, params) -> str:
    """The design summary of `reproduce.summary` as a table with units: what Theorem 4
    guarantees for the parameters of this build (the paper's, or the audited file's)."""
    from reproduce.writers import UNITS_NOTE, design_rows
    rows, verdict, _ = design_rows(records, params)
    body = "".join(f"<tr><td>{esc(g)}</td><td>{esc(q)}</td><td>{esc(v)}</td><td>{esc(u)}</td></tr>"
                   for g, q, v, u in rows)
    return (f"<section id='design-summary' aria-labelledby='design-summary-h'><h2 id='design-summary-h'>"
            f"Design summary for these parameters</h2><div class='scroll'><table class='design'>"
            f"<caption>What Theorem 4 guarantees for the parameters of this build</caption><thead><tr>"
            f"<th scope='col'></th><th scope='col'>quantity</th><th scope='col'>value</th>"
            f"<th scope='col'>unit</th></tr></thead><tbody>{body}</tbody></table></div>"
            f"<p><b>Verdict:</b> {esc(verdict)}</p><p>{esc(UNITS_NOTE)}</p>{_top()}</section>")


def _equation_index(records) -> str:
    rows = []
    for label, rs in outline.equation_index(records):
        shown = f"({label})" if label[0].isdigit() else label
        links = ", ".join(f"<a href='#{esc(r.id)}'><code>{esc(r.id)}</code></a> {MARK[r.status.value]}"
                          for r in rs) or "<i>no claim</i>"
        rows.append(f"<tr id='eq-{esc(label.replace(' ', '-').lower())}'><td>{esc(shown)}</td><td>{links}</td></tr>")
    return (f"<section id='equations' aria-labelledby='equations-h'><h2 id='equations-h'>Equation index"
            f"</h2><p>Every equation of the paper and the claims that check it (status marks: "
            + ", ".join(f"{m} {s}" for s, m in MARK.items()) + ").</p><div class='scroll'>"
            f"<table class='eqindex'><thead><tr><th scope='col'>equation</th><th scope='col'>claims</th>"
            f"</tr></thead><tbody>{''.join(rows)}</tbody></table></div>{_top()}</section>")


def _figures(figures, claims_of) -> str:
    listing = "".join(f"<li><a href='#figure-{esc(f.name)}'>{esc(f.name)}</a>: "
                      f"{_m(f.caption.split('. ')[0].rstrip('.'), ())}</li>" for f in figures)
    out = [f"<nav aria-label='Figure list'><ol class='figure-list'>{listing}</ol></nav>"]
    for f in figures:
        used = ", ".join(f"<a href='#{esc(c)}'><code>{esc(c)}</code></a>" for c in claims_of[f.name])
        href = esc(figure_href(f.name))
        img = f"<img src='{href}' alt='{esc(notation.unicode(f.alt_text))}'>"
        if f.narrow:   # panels stacked at phone width; without the media match, the row
            img = (f"<picture><source media='(max-width: {PHONE_BREAK})' "
                   f"srcset='{esc(figure_href(narrow_name(f.name)))}'>{img}</picture>")
        out.append(f"<figure id='figure-{esc(f.name)}'><a href='{href}'>{img}</a>"
                   f"<figcaption><b>{esc(f.name)}</b>: {_m(f.caption, ())}"
                   f"<br>Claims: {used or 'none'}.</figcaption></figure>")
    return "".join(out)


def _provenance(params, prov) -> str:
    modified = {True: "yes", False: "no", None: "unknown"}[prov["source_modified"]]
    lock = prov["lock"]
    match = {True: "the installed versions match it", None: "no lock file was found",
             False: "the installed versions differ from it: " + ", ".join(lock.get("mismatched", []))}[
        lock["installed_match"]]
    seeds = "".join(f"<li><code>{esc(str(k))}</code>: {esc(str(v))}</li>" for k, v in prov["seeds"].items())
    rebuild = "".join(f"<li><pre>{esc(c)}</pre></li>" for c in prov.get("rebuild", []))
    return (f"<dl><dt>Source commit</dt><dd><code>{esc(prov['source_commit'])}</code> "
            f"(source modified since: {modified})</dd>"
            f"<dt>Parameters sha256 (of their canonical JSON)</dt><dd><code>{esc(prov['parameters_sha256'])}</code></dd>"
            f"<dt>Seeds</dt><dd><ul>{seeds}</ul></dd>"
            f"<dt>Rebuild this page</dt><dd><ol>{rebuild}</ol></dd>"
            f"<dt>Environment</dt><dd>Python {esc(prov['python'])}; every package pinned by "
            f"<code>{esc(lock['file'])}</code> (sha256 <code>{esc(str(lock['sha256']))}</code>); {esc(match)}</dd>"
            f"<dt>Floating-point platform</dt><dd>{esc(platform_words(prov))}</dd></dl>"
            f"<details><summary>Parameters (TOML)</summary><pre>{esc(toml_text(params.to_dict()))}</pre></details>")


def index_html(records, figures, params, provenance, title_text: str) -> str:
    ids = [r.id for r in records]
    figures_of, claims_of = outline.figure_links(records, figures)
    secs = outline.sections(records)
    toc = "".join(f"<li><a href='#{s.anchor}'>{_m(s.title, ())}</a> ({len(s.records)})</li>" for s in secs)
    body = []
    for s in secs:
        body.append(f"<section id='{s.anchor}' aria-labelledby='{s.anchor}-h'><h3 id='{s.anchor}-h'>"
                    f"{_m(s.title, ())}</h3>" + "".join(_claim(r, figures_of, ids) for r in s.records)
                    + _top() + "</section>")
    boxes = "".join(f"<label><input type='checkbox' value='{s}' checked> {_status(s)}</label>"
                    for s in outline.STATUSES)
    return (
        f"<!doctype html><html lang='en'><head><meta charset='utf-8'>"
        f"<meta name='viewport' content='width=device-width, initial-scale=1'>"
        f"<title>{esc(title_text)}</title><style>{STYLE}</style></head><body id='top'>"
        f"<header><h1>{esc(title_text)}</h1><p>Each claim of the paper is an executable check; its verdict "
        f"(<b>holds</b>, <b>refuted</b>, <b>corrected</b>, <b>conditional</b> or <b>inconclusive</b>) comes "
        f"from computation, with the paper's printed value beside what the suite recomputed "
        f"(how it was built: <a href='#provenance'>provenance</a>; how to use and audit: "
        f"<a href='{DOCS}'>the documentation</a>).</p>"
        f"</header>"
        f"<main>{_key_findings(records, ids)}"
        f"<nav aria-label='Contents'><h2 id='contents'>Contents</h2><ol>"
        f"<li><a href='#key-findings'>Key findings</a></li><li><a href='#summary'>Summary</a></li>"
        f"<li><a href='#design-summary'>Design summary</a></li>"
        f"<li><a href='#claims'>Claims by section of the paper</a><ol>{toc}</ol></li>"
        f"<li><a href='#equations'>Equation index</a></li>"
        f"<li><a href='#figures'>Figures</a></li><li><a href='#provenance'>Provenance</a></li></ol></nav>"
        f"<section id='summary'><h2>Summary</h2>{_counts(records)}{_summary_lists(records, ids)}{_top()}</section>"
        f"{_design_summary_section(records, params)}"
        f"<section id='claims'><h2>Claims by section of the paper</h2>"
        f"<fieldset id='status-filter' hidden><legend>Show claims</legend>"
        f"<label for='search-box'>containing the words</label> "
        f"<input type='search' id='search-box' placeholder='e.g. sigma, 47, saturated'><br>{boxes}"
        f" <span id='filter-count' aria-live='polite'></span></fieldset>{''.join(body)}</section>"
        f"{_equation_index(records)}"
        f"<section id='figures'><h2>Figures</h2>{_figures(figures, claims_of)}{_top()}</section>"
        f"<section id='provenance'><h2>Provenance</h2>{_provenance(params, provenance)}{_top()}</section>"
        f"</main><script>{SCRIPT}</script></body></html>\n")
