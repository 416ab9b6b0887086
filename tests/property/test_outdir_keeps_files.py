"""No run ever deletes a file it did not write: random files, links, folders and edits
put into a report folder (strategies.intrusions) survive every later replace, and the
run refuses with one line naming one of them. Calls reproduce.outdir directly (a
report of two files), not a whole `reproduce all` per example."""
import os
import tempfile
from pathlib import Path

import pytest
from hypothesis import example, given

from reproduce import outdir
from tests.property.strategies import intrusions


def _write(folder):
    (folder / "figures").mkdir()
    (folder / "figures" / "a.svg").write_text("<svg/>")
    (folder / "claims.json").write_text("{}")


def _intrude(out: Path, changes) -> dict[Path, bytes | str]:
    """Apply the user's changes; return what must survive (file bytes, link targets)."""
    kept: dict[Path, bytes | str] = {}
    for kind, parts, data in changes:
        path = out.joinpath(*parts)
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            if kind == "dir":
                path.mkdir(exist_ok=True)
            elif kind == "link":
                if path.is_symlink() or path.exists():
                    continue
                path.symlink_to("/etc/hostname")
            elif kind == "append" and path.is_file():
                with open(path, "ab") as f:
                    f.write(b"user's line" + data)
            elif not path.is_dir():
                path.write_bytes(data)
        except OSError:   # a name under a file, and so on: not a change the user could make
            continue
    for p in out.rglob("*"):
        if p.is_symlink():
            kept[p] = os.readlink(p)
        elif p.is_file():
            kept[p] = p.read_bytes()
    return kept


def _survived(kept) -> bool:
    return all((os.readlink(p) == v) if isinstance(v, str) else
               (not p.is_symlink() and p.is_file() and p.read_bytes() == v)
               for p, v in kept.items())


@given(intrusions)
@example([("file", ["notes.txt"], b"mine")])
@example([("append", ["claims.json"], b"")])
@example([("link", ["figures", "b.svg"], b"")])
@example([("dir", ["empty"], b"")])
def test_no_replace_deletes_what_a_user_put_into_the_folder(changes):
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "out"
        outdir.replace(out, _write)
        before = outdir.listing(out)
        kept = _intrude(out, changes)
        changed = outdir.foreign(out) is not None
        if changed:
            with pytest.raises(outdir.OutDirError):
                outdir.guard(out)   # what check runs on an existing folder
        try:
            outdir.replace(out, _write)   # past check: the guard before the swap must hold
            refused = False
        except outdir.OutDirError:
            refused = True
        outdir.recover(out)
        assert (refused, _survived(kept) or not changed,
                sorted(p.name for p in Path(tmp).iterdir())) == (changed, True, ["out"])
        if not changed:   # nothing foreign: the report itself was replaced
            assert outdir.listing(out) == before
