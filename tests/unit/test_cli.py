"""The command line: bad input gets one line naming the key, exit 2, nothing written."""
import json

import pytest

from claims import Context, all_claims, run
from analysis.params import paper
from reproduce import writers
from reproduce.cli import main
from reproduce.provenance import provenance

BAD = [
    ("[controller]\nsigma = -0.1\n", "controller.sigma"),
    ("[controller]\ngains = [1.0, 2.0]\n", "controller.gains"),
    ("[disturbance]\namplitude = -1.0\n", "disturbance.amplitude"),
    ("[model]\ninput_gain = nan\n", "model.input_gain"),
    ("[simulation]\nt_final = inf\n", "simulation.t_final"),
    ("[nope]\nx = 1\n", "[nope]"),
    ("[proof]\nmu = 'one'\n", "proof.mu"),
]


@pytest.mark.parametrize("text, key", BAD, ids=[k for _, k in BAD])
def test_bad_params_one_line_exit_2_nothing_written(tmp_path, capsys, text, key):
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    out = tmp_path / "out"
    code = main(["all", "--params", str(bad), "--out", str(out)])
    err = capsys.readouterr().err.strip().splitlines()
    assert (code, len(err), key in err[0], out.exists()) == (2, 1, True, False)


def test_missing_params_file(tmp_path, capsys):
    code = main(["claim", "n1-23e", "--params", str(tmp_path / "none.toml")])
    assert (code, "cannot read parameter file" in capsys.readouterr().err) == (2, True)


def test_unknown_claim(capsys):
    assert (main(["claim", "no-such-claim"]), "no claim" in capsys.readouterr().err) == (2, True)


def test_claim_prints_its_evidence(capsys):
    main(["claim", "n1-23e"])
    assert capsys.readouterr().out.startswith("n1-23e (23e): holds")


SPINE = [c for c in all_claims() if c.module.rsplit(".", 1)[-1].startswith("eq")]


def _json(ctx):
    records = [run(c, ctx) for c in SPINE]
    return writers.claims_json(records, ctx.params, provenance(ctx.params, {}))


def test_claims_json_is_byte_identical_across_runs():
    assert _json(Context(paper())) == _json(Context(paper()))


def test_claims_json_has_the_documented_shape():
    doc = json.loads(_json(Context(paper())))
    keys = {tuple(sorted(c)) for c in doc["claims"]}
    assert (keys, sorted(doc)) == (
        {("equations", "evidence", "id", "kind", "printed", "recomputed", "statement", "status",
          "where")},
        ["claims", "parameters", "provenance"])


def test_equation_numbers_are_printed_without_parentheses():
    assert all("(" not in e for c in all_claims() for e in c.equations)


def test_bad_system_file_one_line_exit_2(tmp_path, capsys):
    bad = tmp_path / "sys.toml"
    bad.write_text("[system]\nname = 'x'\n")
    code = main(["system", str(bad)])
    err = capsys.readouterr().err.strip().splitlines()
    assert (code, len(err), "system.states" in err[0]) == (2, 1, True)


def test_system_command_checks_a_shipped_file(capsys):
    from importlib import resources as res
    path = res.files("analysis.systems").joinpath("textbook.toml")
    main(["system", str(path)])
    assert "v0-23abc (23a, 23b, 23c): holds" in capsys.readouterr().out


def test_a_failing_check_is_contained_in_an_audit_only():
    from claims import Claim
    from claims._registry import Status
    boom = Claim(id="boom", equations=("0",), statement="s", printed=None,
                 check=lambda ctx: 1 / 0)
    audit = Context(paper().replace({"controller": {"sigma": 0.2}}))
    with pytest.raises(ZeroDivisionError):
        run(boom, Context(paper()))
    assert run(boom, audit, contain=True).status is Status.INCONCLUSIVE


def test_claim_order_does_not_depend_on_import_order():
    leaves = [c.module.rsplit(".", 1)[-1] for c in all_claims()]
    assert leaves == sorted(leaves)


@pytest.mark.parametrize("equation, expected", [("47", "sim-47-pointwise"), ("(64b)", "lie-64b"),
                                                ("64", "lie-64f"), ("22c", "proof-41")])
def test_list_by_equation_finds_the_check(capsys, equation, expected):
    assert main(["list", "--equation", equation]) == 0
    ids = [line.split()[0] for line in capsys.readouterr().out.splitlines()]
    assert expected in ids


def test_list_by_equation_excludes_other_equations(capsys):
    main(["list", "--equation", "4"])
    ids = [line.split()[0] for line in capsys.readouterr().out.splitlines()]
    assert "sim-47-pointwise" not in ids and "hurwitz-62" not in ids


def test_list_by_unknown_equation_is_an_error(capsys):
    assert main(["list", "--equation", "99"]) == 2
    assert "99" in capsys.readouterr().err


def test_every_record_says_what_it_speaks_about():
    kinds = {c.id: c.kind.value for c in all_claims()}
    assert (kinds["hurwitz-62"], kinds["finding-tightness"], kinds["zd-textbook-n2"]) == \
        ("paper", "finding", "system")


def test_the_compile_notice_prints_once_however_many_ask(capsys, monkeypatch):
    import warnings

    from analysis.simulation.core import KernelCompiling
    from reproduce import cli
    monkeypatch.setattr(cli, "_ANNOUNCED", [])
    cli._announce("compiling the simulation kernel (once; numba caches it) ...")
    cli._show_warning(warnings.WarningMessage("compiling the simulation kernel (once; numba caches "
                                              "it) ...", KernelCompiling, "x.py", 1).message,
                      KernelCompiling, "x.py", 1)
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


def test_a_warning_is_one_line_without_the_source_line(capsys, monkeypatch):
    from reproduce import cli
    monkeypatch.setattr(cli, "_WARNED", set())
    for _ in range(3):
        cli._show_warning(UserWarning("an ill-conditioned matrix"), UserWarning,
                          __file__, 1, line="x = solve(a, b)  # the suite's own code")
    assert capsys.readouterr().err.splitlines() == [
        "reproduce: warning: UserWarning: an ill-conditioned matrix"]


def test_the_source_index_names_the_module_of_every_literal_claim_id():
    """get(ID) imports only the module the index names; an index that missed or misplaced
    an id would import the wrong module (or all of them) and this fails."""
    from claims._registry import _index, some_claims
    literal, computed = _index()
    registered = {c.id: c.module for c in all_claims()}
    assert {i: registered[i] for i in literal} == literal
    assert all(i in literal or m in computed for i, m in registered.items())
    assert set(computed) == {"claims.model.eq64_lie_derivatives", "claims.systems.zd_systems"}
    chosen = ["region-certified", "hurwitz-62", "n2-22a"]
    assert [c.id for c in some_claims(chosen)] == [c.id for c in all_claims() if c.id in chosen]
