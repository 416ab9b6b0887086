"""Build the report: run every claim, draw every figure, write report/ atomically."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

from analysis.params import load  # noqa: E402
from claims import Context, all_claims  # noqa: E402
from reproduce import page, writers  # noqa: E402
from reproduce._progress import progress  # noqa: E402
from reproduce.figures import all_figures  # noqa: E402
from reproduce.images import SVG_RC, _image, figure_bytes  # noqa: E402,F401 (re-exported)
from reproduce import outdir  # noqa: E402
from reproduce.paths import README, ROOT, Layout  # noqa: E402
from reproduce.provenance import provenance  # noqa: E402
from reproduce.uptodate import put_table  # noqa: E402

TITLE = ("Verification of 'Tracking Controller Design for Diving Behavior of an "
         "Unmanned Underwater Vehicle'")


@dataclass(frozen=True)
class Build:
    layout: Layout
    records: tuple
    figures: tuple
    cached: int = 0       # records and figures read from the result cache
    invalid: int = 0      # cache entries that did not verify (recomputed)

    @property
    def contained(self) -> bool:
        """Whether a claim's exception was contained into its record (an error that may
        not recur: such a build is not remembered as up to date)."""
        return any(r.contained for r in self.records)


def _seeds(records, params) -> dict:
    """Every seed a verdict depends on: the Monte Carlo's, and any a claim states."""
    seeds = {"simulation.mc_seed": params.simulation.mc_seed,
             "hypothesis": "tests only; profile 'ci' is derandomized"}
    seeds.update({r.id: r.evidence["seed"] for r in records if "seed" in r.evidence})
    return seeds


def build_all(params_path: str | None, out: Path, ctx: Context | None = None, *,
              cache_dir: Path | None = None, fresh: bool = False, jobs: int = 1,
              before_compute=None) -> Build:
    """Check `out` and validate parameters first (OutDirError, ParameterError before any
    computing), then build into a staging folder and swap it in (reproduce.outdir), so a
    failure or a kill leaves the previous report complete.

    `ctx` lets a caller reuse claim results already computed for the same parameters.
    cache_dir : the result cache (reproduce.cache), or None to compute everything
    fresh : recompute everything (and refresh the cache entries)
    jobs : worker processes for the claims and figures not cached (reproduce.evaluate)
    before_compute : called with the claims and figures not cached, if any, before
        computing them (reproduce.evaluate)
    """
    from reproduce.evaluate import evaluate
    out = outdir.check(out, ROOT)
    outdir.recover(out)   # a killed run's leftovers, before the long computation
    ctx = ctx or Context(load(params_path), progress=progress)
    params = ctx.params
    figures = tuple(all_figures())
    done = evaluate(all_claims(), figures, ctx, contain=not ctx.is_default, store_root=cache_dir,
                    fresh=fresh, jobs=jobs, progress=progress, before_compute=before_compute)
    records, images = done.records, done.images
    prov = provenance(params, _seeds(records, params), ctx.is_default)

    def write(staging: Path) -> None:
        layout = Layout(staging)
        layout.figures.mkdir()
        for name, data in images.items():
            layout.figure(name).write_bytes(data)
        layout.claims_json.write_text(writers.claims_json(records, params, prov))
        layout.report_md.write_text(writers.markdown(records, figures, params, prov, TITLE))
        layout.index_html.write_text(page.index_html(records, figures, params, prov, TITLE))

    return Build(Layout(outdir.replace(out, write)), records, figures,
                 done.counts.hits, done.counts.invalid)


def update_readme(records, readme: Path = README) -> str | None:
    """Replace the findings table between the README markers; the table, or None if the
    markers are absent."""
    table = writers.findings_table(records)
    return table if put_table(table, readme) else None


def system_report(system_path: str, params_path: str | None, fresh: bool = False) -> str:
    """The zero-dynamics checks of a user's system file, one block per check; remembered in
    the result cache (reproduce.cache) under the file's sha256, the parameters, the code of
    the checks and the library versions, so checking the same file again costs a read (its
    SOS/LMI certificates are not solved again); `fresh` recomputes."""
    import hashlib
    from analysis.systems.files import load as load_system
    from claims.systems.zd_systems import system_verdicts
    from reproduce import cache as C
    spec = load_system(system_path)   # validated (regular file, size, layout) before reading it again
    params = load(params_path)
    digest = hashlib.sha256(Path(system_path).read_bytes()).hexdigest()
    store = C.Store(C.default_dir(), "systems", lambda v: isinstance(v, str))
    key = C.result_key(f"system:{digest}", ["claims.systems.zd_systems"], params, False)
    text = None if fresh else store.get(key)
    if text is None:
        lines = [f"system: {spec.name}"]
        for suffix, eqs, statement, verdict in system_verdicts(spec, params.reference):
            lines += [f"{suffix} ({', '.join(eqs)}): {verdict.status.value}", f"  {statement}",
                      f"  {verdict.finding}"]
        text = "\n".join(lines)
        store.put(key, text)
    return text
