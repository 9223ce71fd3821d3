"""The mutation harness (``mutants/``) stays applicable: every mutant's target text is still in
the code exactly once and its tests exist. When a refactor changes a target, this fails: update
the mutant in ``mutants/mutants.toml`` to the same mistake in the new code."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def harness():
    spec = importlib.util.spec_from_file_location("fcvr_mutants", ROOT / "mutants" / "run.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up
    spec.loader.exec_module(module)
    return module


def test_every_mutant_applies_and_has_tests(harness):
    mutants = harness.load()
    assert len(mutants) >= 20
    assert harness.check(mutants) == []
    covered = {m.file.split("/")[0] if "/" in m.file else m.file for m in mutants}
    assert {"glsl_replacements", "fcvr_vtk"} <= covered
    assert any(m.file.startswith("fcvr_vtk/lines/") for m in mutants)
    assert any(m.file.startswith("fcvr_vtk/io/") for m in mutants)


def test_a_vanished_target_fails_loudly(harness, tmp_path):
    definitions = tmp_path / "mutants.toml"
    definitions.write_text(
        '[[mutant]]\nid = "gone"\nfile = "fcvr_vtk/lines/view.py"\n'
        'find = "text that is not there"\nreplace = "x"\ntests = ["tests/test_lines_torus.py"]\n'
    )
    (problem,) = harness.check(harness.load(definitions))
    assert "gone" in problem and "occurs 0 times" in problem
    definitions.write_text('[[mutant]]\nid = "no-tests"\nfile = "x"\nfind = "a"\nreplace = "b"\n')
    with pytest.raises(harness.HarnessError, match="either tests or equivalent"):
        harness.load(definitions)
