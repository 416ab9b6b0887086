"""Refresh the design records' stored inputs (claims/design/*.json), which the records
re-verify on every run and never trust:

    python -m reproduce.design.store DESIGN_OUT

DESIGN_OUT is the output of `reproduce design examples/design.toml`; its candidates and
Pareto set become claims/design/default_search.json (with each verified certificate's
rationals, which the record re-verifies exactly). The certified design
(CERTIFIED: gains, sigma, limit, gain range) is certified afresh and stored with its
rational certificate in claims/design/certified_design.json.
"""
from __future__ import annotations

import csv
import json
import sys
from pathlib import Path

from analysis.certify.saturated import saturated_region
from analysis.params import paper

HERE = Path(__file__).resolve().parents[2] / "claims" / "design"
# chosen from the default search's neighbourhood: (1, 3, 3) keeps kappa n2 n3 > n1 down to
# kappa = 1/9, and sigma = 0.2 is the slowest of the candidates certified down to 0.4
CERTIFIED = {"gains": [1.0, 3.0, 3.0], "sigma": 0.2, "limit_deg": 20.0, "gain_ratio": [0.4, 1.0]}
KEEP = ("controller", "controller_kind", "sigma", "gains[0]", "gains[1]", "gains[2]", "q[0]",
        "q[1]", "q[2]", "r", "feasible", "fails", "cert_status", "cert_width_m", "cert_reason",
        "cert_interval", "cert_limit_binds", "certificate",
        "mc_tracked_fraction", "mc_tail_error_m", "mc_rms_u_deg", "mc_peak_u_deg",
        "robust_margin", "gain_ratio_lower", "critical_ts_s", "noise_command_deg", "pareto")


def _num(v: str):
    if v in ("", None):
        return None
    if v in ("True", "False"):
        return v == "True"
    if v[:1] in ("{", "["):
        return json.loads(v)   # the certificate and its interval, written as JSON in the CSV
    try:
        return float(v)
    except ValueError:
        return v


def main(out: str) -> None:
    rows = [{k: _num(r.get(k)) for k in KEEP} for r in csv.DictReader(open(Path(out) / "design.csv"))]
    manifest = json.loads((Path(out) / "design.json").read_text())
    data = {"source": "reproduce design examples/design.toml", "settings": manifest["settings"],
            "objectives": manifest["objectives"], "rows": rows}
    (HERE / "default_search.json").write_text(json.dumps(data, indent=1, sort_keys=True) + "\n")
    c = CERTIFIED
    params = paper().replace({"controller": {"gains": c["gains"], "sigma": c["sigma"]}})
    region = saturated_region(params, c["limit_deg"], tuple(c["gain_ratio"]))
    if not region.verified:
        raise SystemExit(f"not certified: {region.reason}")
    (HERE / "certified_design.json").write_text(
        json.dumps({**c, "certificate": region.to_json()}, indent=1, sort_keys=True) + "\n")


if __name__ == "__main__":
    main(sys.argv[1])
