"""`reproduce audit FILE --watch` (reproduce.watch): one answer per distinct content of the
file, a bad edit answered with its one error line while watching goes on, Ctrl-C ends."""
from __future__ import annotations

import time

import pytest

from reproduce import cli
from reproduce.watch import watch


def _stepper(steps):
    """A wait() that applies the next edit each call, then ends the watch like Ctrl-C."""
    todo = list(steps)

    def wait():
        if not todo:
            raise KeyboardInterrupt
        todo.pop(0)()
    return wait


def test_one_answer_per_distinct_content(tmp_path, capsys):
    f = tmp_path / "d.toml"
    f.write_text("a")
    answers = []

    def answer():
        answers.append(f.read_text())
        return f"answer {len(answers)}"
    steps = [lambda: None,                          # nothing changed: no answer
             lambda: f.write_text("b"),
             lambda: (f.write_text("b"), f.touch()),  # touched, same bytes: no answer
             lambda: f.unlink(),
             lambda: f.write_text("c")]
    with pytest.raises(KeyboardInterrupt):
        watch(f, answer, lambda exc: None, wait=_stepper(steps))
    out = capsys.readouterr().out
    assert answers == ["a", "b", "c"] and "cannot be read; waiting for it" in out


def test_an_unknown_error_is_not_swallowed(tmp_path):
    f = tmp_path / "d.toml"
    f.write_text("a")
    with pytest.raises(ZeroDivisionError):
        watch(f, lambda: 1 / 0, lambda exc: None, wait=_stepper([]))


def test_the_cli_watches_answers_a_bad_edit_and_ends_on_ctrl_c(tmp_path, capsys, monkeypatch):
    import reproduce.summary as summary
    calls = []
    monkeypatch.setenv("REPRODUCE_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setattr(summary, "audit", lambda path, *a, **k: (calls.append(path), (f"audit {len(calls)}", 0, True))[1])
    f = tmp_path / "d.toml"
    f.write_text("[controller]\nsigma = 0.2\n")
    steps = [lambda: f.write_text("[controller]\nsigma = -1\n"),
             lambda: f.write_text("[controller]\nsigma = 0.3\n"),
             lambda: f.write_text("[controller]\nsigma = 0.2\n")]   # audited before: cached
    monkeypatch.setattr(time, "sleep", lambda s, _w=_stepper(steps): _w())
    code = cli.main(["audit", str(f), "--watch"])
    out, err = capsys.readouterr()
    assert (code, len(calls), out.count("== audit of"), "audit 1" in out, "audit 2" in out,
            out.count("reproduce: error: controller.sigma"), err.strip()) == \
        (130, 2, 4, True, True, 1, "reproduce: interrupted")


def test_watch_needs_a_file(capsys):
    assert cli.main(["audit", "paper", "--watch"]) == 2
    assert "--watch needs a parameter file" in capsys.readouterr().err
