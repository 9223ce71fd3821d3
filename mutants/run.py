"""The mutation harness: apply each mutant of ``mutants.toml`` to a copy of the project, run its
tests, report killed / survived, and write the score to ``docs/mutants.md`` (the latest result
of each mutant is kept in ``mutants/results.json``).

    python mutants/run.py                  # every mutant (make mutants)
    python mutants/run.py dw-kr-sign ...   # some of them (their results are updated)
    python mutants/run.py --check          # only check that every mutant still applies

The copy lives in a temporary folder and is imported instead of the editable install (through
``PYTHONPATH``, which comes before the install's finder), so the working tree is never edited
and a run can be interrupted at any time. The unmutated copy must pass every listed test first
(the baseline); a mutant is *killed* when its tests fail, *survived* when they pass, and an
*error* when pytest could not run them (exit code other than 0 or 1) or timed out.
"""

from __future__ import annotations

import argparse
import dataclasses
import datetime
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DEFINITIONS = ROOT / "mutants" / "mutants.toml"
REPORT = ROOT / "docs" / "mutants.md"
#: the latest result of every mutant run (a run of some mutants updates theirs)
RESULTS = ROOT / "mutants" / "results.json"
#: the project's folders copied, and the import names they are installed under (pyproject.toml)
PACKAGES = {"fcvr_vtk": "fcvr_vtk", "app": "fcvr_app", "glsl_replacements": "fcvr_glsl",
            "resources": "fcvr_resources"}
COPIED = [*PACKAGES, "tests", "pyproject.toml"]
TIMEOUT_S = 900


class HarnessError(Exception):
    """A mutant that no longer applies, or a broken definition: fix mutants.toml."""


@dataclasses.dataclass(frozen=True)
class Mutant:
    id: str
    file: str
    edits: tuple[tuple[str, str], ...]
    tests: tuple[str, ...]
    wrong: str
    equivalent: str

    def apply(self, text: str) -> str:
        """``text`` with every edit made; each target must occur exactly once."""
        for find, replace in self.edits:
            count = text.count(find)
            if count != 1:
                raise HarnessError(
                    f"mutant {self.id}: its target text occurs {count} times in {self.file} "
                    f"(must be once): {find!r}"
                )
            text = text.replace(find, replace)
        return text


def load(path: Path = DEFINITIONS) -> list[Mutant]:
    """The mutants of ``path``, with their definitions checked."""
    entries = tomllib.loads(path.read_text(encoding="utf-8")).get("mutant", [])
    mutants, seen = [], set()
    for entry in entries:
        ident = entry.get("id", "?")
        edits, n = [], 1
        while f"find{'' if n == 1 else n}" in entry:
            suffix = "" if n == 1 else str(n)
            edits.append((entry[f"find{suffix}"], entry[f"replace{suffix}"]))
            n += 1
        tests, equivalent = tuple(entry.get("tests", ())), entry.get("equivalent", "")
        if ident in seen or not edits or bool(tests) == bool(equivalent):
            raise HarnessError(
                f"mutant {ident}: needs a unique id, find/replace and either tests or equivalent"
            )
        seen.add(ident)
        mutants.append(
            Mutant(ident, entry["file"], tuple(edits), tests, entry.get("wrong", ""), equivalent)
        )
    return mutants


def _test_exists(spec: str) -> bool:
    """A pytest argument ``file[::name]`` names an existing file and test function."""
    file, _, name = spec.partition("::")
    path = ROOT / file
    if not path.is_file():
        return False
    return not name or f"def {name.split('[')[0]}(" in path.read_text(encoding="utf-8")


def check(mutants: list[Mutant]) -> list[str]:
    """Problems that stop mutants from applying: a vanished target text, a missing test."""
    problems = []
    for m in mutants:
        target = ROOT / m.file
        try:
            m.apply(target.read_text(encoding="utf-8"))
        except FileNotFoundError:
            problems.append(f"mutant {m.id}: {m.file} does not exist")
        except HarnessError as exc:
            problems.append(str(exc))
        problems += [f"mutant {m.id}: no test {t}" for t in m.tests if not _test_exists(t)]
    return problems


def _copy(to: Path) -> Path:
    """The project copied to ``to/src`` and its import path ``to/path``; returns the latter."""
    src, path = to / "src", to / "path"
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", ".pytest_cache")
    for name in COPIED:
        source = ROOT / name
        if source.is_dir():
            shutil.copytree(source, src / name, ignore=ignore)
        else:
            src.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, src / name)
    path.mkdir()
    for folder, package in PACKAGES.items():
        (path / package).symlink_to(src / folder, target_is_directory=True)
    return path


def _environment(path: Path) -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(path), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    # the tests' real scans are found next to the original checkout, not the copy
    env.setdefault("FCVR_SHARED_DATA", str(ROOT.parent / "shared" / "data"))
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    return env


def _pytest(src: Path, env: dict[str, str], tests: tuple[str, ...]) -> tuple[int, float]:
    """pytest's exit code (-1 on timeout) and seconds for ``tests`` in the copy."""
    t0 = time.perf_counter()
    cmd = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *tests]
    try:
        done = subprocess.run(cmd, cwd=src, env=env, capture_output=True, timeout=TIMEOUT_S)
        code = done.returncode
    except subprocess.TimeoutExpired:
        code = -1
    return code, time.perf_counter() - t0


def _imports_the_copy(src: Path, env: dict[str, str]) -> bool:
    """Python started as the tests are (in the copy, with ``env``) imports the copy."""
    probe = "import fcvr_vtk, fcvr_glsl; print(fcvr_vtk.__file__); print(fcvr_glsl.__file__)"
    out = subprocess.run(
        [sys.executable, "-c", probe], cwd=src, env=env, capture_output=True, text=True
    )
    files = out.stdout.split()
    return len(files) == 2 and all(Path(f).is_relative_to(src.parent) for f in files)


def run(mutants: list[Mutant], log=print) -> list[dict]:
    """Run ``mutants`` (see the module docstring); one result dict per mutant."""
    results = []
    with tempfile.TemporaryDirectory(prefix="fcvr-mutants-") as tmp:
        path = _copy(Path(tmp))
        src = Path(tmp) / "src"
        env = _environment(path)
        if not _imports_the_copy(src, env):
            raise HarnessError("the copy is not what Python imports: the mutants would not apply")
        tested = [m for m in mutants if m.tests]
        baseline = tuple(dict.fromkeys(t for m in tested for t in m.tests))
        if baseline:
            code, seconds = _pytest(src, env, baseline)
            log(f"baseline: {len(baseline)} test selections, exit {code}, {seconds:.0f} s")
            if code != 0:
                raise HarnessError(f"the unmutated tests fail (exit {code}): fix them first")
        for m in mutants:
            if not m.tests:
                results.append({"id": m.id, "status": "equivalent", "seconds": 0.0})
                log(f"{m.id}: equivalent ({m.equivalent})")
                continue
            target = src / m.file
            original = target.read_text(encoding="utf-8")
            target.write_text(m.apply(original), encoding="utf-8")
            try:
                code, seconds = _pytest(src, env, m.tests)
            finally:
                target.write_text(original, encoding="utf-8")
            status = {0: "survived", 1: "killed", -1: "error (timeout)"}.get(code, f"error ({code})")
            results.append({"id": m.id, "status": status, "seconds": seconds})
            log(f"{m.id}: {status} in {seconds:.0f} s")
    return results


def report(mutants: list[Mutant], by_id: dict[str, dict]) -> str:
    """The markdown of ``docs/mutants.md`` from the latest result of each mutant."""
    results = [by_id[m.id] for m in mutants if m.id in by_id]
    killed = sum(r["status"] == "killed" for r in results)
    equivalent = sum(r["status"] == "equivalent" for r in results)
    tested = len(results) - equivalent
    runs = sorted({f"{r['date']} (load {r['load']})" for r in results})
    lines = [
        "# Mutation score",
        "",
        "Generated by `make mutants` (`mutants/run.py`; the mutants are defined in "
        "`mutants/mutants.toml`). Each mutant is a wrong version of the maths applied to a copy "
        "of the project; its tests must fail. `tests/test_mutants.py` checks in every test run "
        "that each mutant still applies to the code (its target text occurs exactly once), so a "
        "refactor that changes a target must update the mutant to the same mistake in the new "
        "code.",
        "",
        f"**{killed} of {tested} mutants killed**, {equivalent} equivalent "
        f"({len(results)} of {len(mutants)} defined have a result); runs: {', '.join(runs)}.",
        "",
        "| mutant | file | the mistake | tests | result | s |",
        "|---|---|---|---|---|---|",
    ]
    for m in mutants:
        r = by_id.get(m.id)
        if r is None:
            continue
        what = m.wrong or m.equivalent
        if m.equivalent:
            what = f"equivalent: {m.equivalent}"
        tests = ", ".join(f"`{t.removeprefix('tests/')}`" for t in m.tests) or "–"
        lines.append(
            f"| `{m.id}` | `{m.file}` | {what} | {tests} | {r['status']} | {r['seconds']:.0f} |"
        )
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("ids", nargs="*", help="mutants to run (default: all)")
    parser.add_argument("--check", action="store_true", help="only check that they apply")
    args = parser.parse_args(argv)
    try:
        mutants = load()
        problems = check(mutants)
        if problems:
            raise HarnessError("\n".join(problems))
        if args.check:
            print(f"{len(mutants)} mutants apply")
            return 0
        unknown = set(args.ids) - {m.id for m in mutants}
        if unknown:
            raise HarnessError(f"unknown mutant(s): {', '.join(sorted(unknown))}")
        chosen = [m for m in mutants if not args.ids or m.id in args.ids]
        results = run(chosen)
    except HarnessError as exc:
        print(f"mutants: {exc}", file=sys.stderr)
        return 2
    stamp = {
        "date": datetime.date.today().isoformat(),
        "load": ", ".join(f"{x:.1f}" for x in os.getloadavg()),
    }
    latest = json.loads(RESULTS.read_text(encoding="utf-8")) if RESULTS.exists() else {}
    latest = {k: v for k, v in latest.items() if k in {m.id for m in mutants}}
    latest.update({r["id"]: {**r, **stamp} for r in results})
    RESULTS.write_text(json.dumps(latest, indent=1, sort_keys=True) + "\n", encoding="utf-8")
    REPORT.write_text(report(mutants, latest), encoding="utf-8")
    print(f"wrote {REPORT.relative_to(ROOT)} and {RESULTS.relative_to(ROOT)}")
    survived = [r["id"] for r in results if r["status"] not in ("killed", "equivalent")]
    print(f"{len(results) - len(survived)} of {len(results)} killed or equivalent"
          + (f"; not killed: {', '.join(survived)}" if survived else ""))
    return 1 if survived else 0


if __name__ == "__main__":
    sys.exit(main())
