"""Collect every registered claim as one pytest item.

On the paper's defaults a claim whose declared finding is `refuted` or
`corrected` is reported as xfail with the computed one-line finding; if it
starts holding, or its status drifts, the item fails. With `--params FILE`
a claim passes where it holds (or holds on its stated domain) and fails with
its evidence where its condition fails for FILE's parameters; a claim that fails
as it does on the paper's parameters (an error of the paper, e.g. (23d)'s rate)
stays an xfail. `inconclusive` (not applicable, not comparable, not decided) is a
skip with its reason. When tests/ runs too and builds the session's report
(tests/conftest.py), the items read its records instead of computing them. The
terminal summary counts the claims by kind and status.
"""
from __future__ import annotations

import inspect
import json

import pytest

from analysis.params import ParameterError
from claims import Context, Status, all_claims, run, shared_context
from claims._registry import count_by_kind, counts_line


def _context(config) -> Context:
    try:
        return shared_context(config.getoption("--params"))
    except ParameterError as exc:
        raise pytest.UsageError(f"--params: {exc}") from None


class ClaimFile(pytest.File):
    def collect(self):
        for c in all_claims():
            if c.module == _module_name(self.path):
                yield ClaimItem.from_parent(self, name=c.id, claim=c)


class ClaimFailed(AssertionError):
    pass


class ClaimItem(pytest.Item):
    def __init__(self, *, claim, **kwargs):
        super().__init__(**kwargs)
        self.claim = claim

    def runtest(self):
        ctx = _context(self.config)
        report = self.config.pluginmanager.get_plugin("uuv_session_report")
        if report is not None and report.needed:   # tests/conftest.py: the session's report
            report.load()                          # puts its records into ctx
        record = run(self.claim, ctx)
        self.user_properties += [("status", record.status.value), ("kind", record.kind.value),
                                 ("not_applicable", record.not_applicable),
                                 ("vacuous", record.vacuous)]
        expect = self.claim.expect
        if expect is not None and record.status == expect:
            pytest.xfail(f"{record.status.value}: {record.finding}")
        if expect is not None and ctx.is_default:
            raise ClaimFailed(
                f"on the paper's defaults this claim was found {expect.value}, now "
                f"{record.status.value}: {record.finding}\n{_dump(record)}")
        if record.status == Status.INCONCLUSIVE:
            raise pytest.skip.Exception(f"inconclusive: {record.finding}", _use_item_location=True)
        if not record.status.passes:
            raise ClaimFailed(f"{record.status.value}: {record.finding}\n{_dump(record)}")

    def repr_failure(self, excinfo):
        if isinstance(excinfo.value, ClaimFailed):
            return str(excinfo.value)
        return super().repr_failure(excinfo)

    def reportinfo(self):
        line = inspect.getsourcelines(self.claim.check)[1] - 1
        return self.path, line, f"claim {self.claim.id} ({', '.join(self.claim.equations)})"


def _module_name(path) -> str:
    """claims/proof/eq41_iss.py -> claims.proof.eq41_iss."""
    parts = path.with_suffix("").parts
    return ".".join(parts[len(parts) - 1 - parts[::-1].index("claims"):])


def _dump(record) -> str:
    return json.dumps(record.to_json(), indent=2, sort_keys=True)


def pytest_collect_file(parent, file_path):
    if (file_path.suffix == ".py" and "claims" in file_path.parent.parts
            and not file_path.name.startswith(("_", "conftest"))):
        return ClaimFile.from_parent(parent, path=file_path)


def pytest_terminal_summary(terminalreporter):
    rows = []
    for reports in terminalreporter.stats.values():
        for rep in reports:
            props = dict(getattr(rep, "user_properties", ()) or ())
            if getattr(rep, "when", None) == "call" and "kind" in props:
                rows.append((props["kind"], props["status"], props["not_applicable"], props["vacuous"]))
    if not rows:
        return
    terminalreporter.section("claims by kind")
    for line in counts_line(count_by_kind(rows)).split("; "):
        terminalreporter.write_line(line)
