"""The sweep manifest's journal: finished cases recorded as lines between rewrites."""

from __future__ import annotations

import json

from loadcalc.store.sweep_store import JOURNAL, journal_case, read_manifest, write_manifest


def test_the_journal_replays_over_the_manifest_and_a_torn_line_is_dropped(tmp_path):
    """A case finished after the last rewrite is read from the journal (its entry replaces
    the pending one); a last line cut by a kill is ignored; a rewrite folds the journal in
    and removes it."""
    manifest = {"sweep": "s", "cases": {n: {"status": "pending"} for n in ("a", "b", "c")}}
    write_manifest(tmp_path, manifest)
    journal_case(tmp_path, "a", {"status": "done", "wall": 1.0})
    journal_case(tmp_path, "b", {"status": "failed", "error": "x"})
    with open(tmp_path / JOURNAL, "a", encoding="utf-8") as f:
        f.write('{"name": "c", "entry": {"stat')  # killed mid-line
    got = read_manifest(tmp_path)["cases"]
    assert got["a"] == {"status": "done", "wall": 1.0}
    assert got["b"]["status"] == "failed"
    assert got["c"] == {"status": "pending"}
    on_disk = json.loads((tmp_path / "manifest.json").read_text())["cases"]
    assert on_disk["a"] == {"status": "pending"}  # the manifest itself not yet rewritten
    manifest["cases"]["a"] = got["a"]
    write_manifest(tmp_path, manifest)
    assert not (tmp_path / JOURNAL).exists()
    assert read_manifest(tmp_path)["cases"]["a"]["status"] == "done"
