"""Build the report: run every claim, draw every figure, write report/ atomically."""
from __future__ import annotations

import io
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

from analysis.params import load  # noqa: E402
from claims import Context, all_claims, get, run  # noqa: E402
from reproduce import page, writers  # noqa: E402
from reproduce._progress import progress  # noqa: E402
from reproduce.figures import all_figures  # noqa: E402
from reproduce import outdir  # noqa: E402
from reproduce.paths import README, ROOT, Layout  # noqa: E402
from reproduce.provenance import provenance  # noqa: E402

TITLE = ("Verification of 'Tracking Controller Design for Diving Behavior of an "
         "Unmanned Underwater Vehicle'")
README_START, README_END = "<!-- findings:start -->", "<!-- findings:end -->"


@dataclass(frozen=True)
class Build:
    layout: Layout
    records: tuple
    figures: tuple


# a fixed salt for the SVG element ids and no date: a rebuild is byte-identical
SVG_RC = {"svg.hashsalt": "uuv-diving-report", "svg.fonttype": "none"}   # text as text: searchable, selectable


def figure_bytes(fig) -> bytes:
    """The figure as SVG (text as SVG text, searchable and selectable; a browser without
    the font substitutes a sans-serif); artists
    marked rasterized (dense filled contours) are embedded at 200 dpi."""
    buf = io.BytesIO()
    with matplotlib.rc_context(SVG_RC):
        fig.savefig(buf, format="svg", dpi=200, metadata={"Date": None, "Creator": None})
    return buf.getvalue()


def _image(fig, ctx) -> bytes:
    """The figure as SVG; in an audit of other parameters, a figure that cannot be drawn
    or rendered there (e.g. a raster overflow at extreme scales) is replaced by a panel
    that says why (on the paper's defaults every figure must draw)."""
    try:
        return figure_bytes(fig.draw(ctx))
    except Exception as exc:
        if ctx.is_default:
            raise
        from matplotlib.figure import Figure
        out = Figure(figsize=(8, 2))
        out.text(0.02, 0.5, f"{fig.name}: not drawn for these parameters\n"
                            f"{type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''}",
                 va="center", fontsize=9)
        return figure_bytes(out)


def _seeds(records, params) -> dict:
    """Every seed a verdict depends on: the Monte Carlo's, and any a claim states."""
    seeds = {"simulation.mc_seed": params.simulation.mc_seed,
             "hypothesis": "tests only; profile 'ci' is derandomized"}
    seeds.update({r.id: r.evidence["seed"] for r in records if "seed" in r.evidence})
    return seeds


def build_all(params_path: str | None, out: Path, ctx: Context | None = None) -> Build:
    """Check `out` and validate parameters first (OutDirError, ParameterError before any
    computing), then build into a staging folder and swap it in (reproduce.outdir), so a
    failure or a kill leaves the previous report complete.

    `ctx` lets a caller reuse claim results already computed for the same parameters.
    """
    out = outdir.check(out, ROOT)
    outdir.recover(out)   # a killed run's leftovers, before the long computation
    ctx = ctx or Context(load(params_path), progress=progress)
    params = ctx.params
    records = tuple(run(c, ctx, contain=not ctx.is_default)
                    for c in progress(all_claims(), "claims "))
    figures = tuple(all_figures())
    images = {f.name: _image(f, ctx) for f in progress(figures, "figures")}
    prov = provenance(params, _seeds(records, params), ctx.is_default)

    def write(staging: Path) -> None:
        layout = Layout(staging)
        layout.figures.mkdir()
        for name, data in images.items():
            layout.figure(name).write_bytes(data)
        layout.claims_json.write_text(writers.claims_json(records, params, prov))
        layout.report_md.write_text(writers.markdown(records, figures, params, prov, TITLE))
        layout.index_html.write_text(page.index_html(records, figures, params, prov, TITLE))

    return Build(Layout(outdir.replace(out, write)), records, figures)


def update_readme(records, readme: Path = README) -> bool:
    """Replace the findings table between the README markers; False if markers are absent."""
    text = readme.read_text()
    if README_START not in text or README_END not in text:
        return False
    head, rest = text.split(README_START, 1)
    _, tail = rest.split(README_END, 1)
    table = writers.findings_table(records)
    readme.write_text(f"{head}{README_START}\n{table}\n{README_END}{tail}")
    return True


def system_report(system_path: str, params_path: str | None) -> str:
    """The zero-dynamics checks of a user's system file, one block per check."""
    from analysis.systems.files import load as load_system
    from claims.systems.zd_systems import system_verdicts
    spec = load_system(system_path)
    lines = [f"system: {spec.name}"]
    for suffix, eqs, statement, verdict in system_verdicts(spec, load(params_path).reference):
        lines += [f"{suffix} ({', '.join(eqs)}): {verdict.status.value}", f"  {statement}",
                  f"  {verdict.finding}"]
    return "\n".join(lines)


def one_claim(claim_id: str, params_path: str | None):
    params = load(params_path)
    return run(get(claim_id), Context(params, progress=progress))
