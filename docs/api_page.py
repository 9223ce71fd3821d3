"""Write docs/api.md from the docstrings of fcvr_vtk's public names (``fcvr_vtk.__all__``).

    python docs/api_page.py          # rewrites docs/api.md
    python docs/api_page.py --check  # exit 1 when docs/api.md is not what the docstrings give

Rerun it after changing a public docstring. tests/test_api.py checks that every public name
has its section in the page (not the exact text, so that a docstring edit elsewhere does not
fail the suite).
"""

from __future__ import annotations

import inspect
import re
import sys
from pathlib import Path

import fcvr_vtk

PAGE = Path(__file__).with_name("api.md")

#: section title -> public names, in the order the page lists them
GROUPS = {
    "Loading": ["load", "Volume", "as_volume", "scan_dicom", "DicomScan", "SeriesInfo",
                "sample_path", "PatientIdentity", "LoadWarning"],
    "The scene": ["Scene", "Focus", "Context", "Sampling", "SceneCamera", "Camera", "Lines",
                  "TimeCritical", "Adaptive", "Lighting", "Style", "Region", "Clip",
                  "initial_scene", "preset_names", "describe_preset", "style_names", "describe_style",
                  "apply_style"],
    "Rendering": ["render_image", "OffscreenRenderer", "RenderResult", "add_focus_context",
                  "FocusContextHandle", "FocusContextVolume", "ClientSideRenderingWarning"],
    "Lines": ["extract_lines", "LineExtractor"],
    "NPR filters (VTK image algorithms)": ["CannyFilter", "SobelFilter",
                                           "DifferenceOfGaussiansFilter", "KuwaharaFilter",
                                           "SaturationFilter"],
    "Errors": ["FcvrError", "SceneError", "VolumeLoadError", "MemoryBudgetError"],
}  # fmt: skip

HEADER = """# API reference

Generated from the docstrings by `python docs/api_page.py` (do not edit by hand). Everything
listed here is `fcvr_vtk.NAME`; anything else (submodules, names with a leading underscore) is
private by convention. Wherever a volume is taken, a `pyvista.ImageData` or a 3-D numpy array
(`array[k, j, i]`, with `spacing=`) is taken too (see `as_volume`). Every example below runs in
the test suite.
"""


def _signature(name: str, obj) -> str:
    try:
        target = obj
        text = str(inspect.signature(target))
    except (TypeError, ValueError):
        return name
    text = re.sub(r" at 0x[0-9a-f]+", "", text)
    return f"{name}{text}".replace("'", "")


#: numpydoc sections whose entries are ``name : type`` lines with indented descriptions
LIST_SECTIONS = ("Parameters", "Returns", "Raises", "Attributes", "Yields", "Other Parameters")


def _body(doc: str) -> str:
    """Numpydoc as markdown: section underlines become bold headings, the entries of parameter
    lists bullets, doctest blocks code."""
    out: list[str] = []
    lines = doc.splitlines()
    i = 0
    in_code = False
    section = ""
    while i < len(lines):
        line = lines[i]
        nxt = lines[i + 1] if i + 1 < len(lines) else ""
        if line.strip() and set(nxt.strip()) == {"-"} and len(nxt.strip()) >= 3:
            if in_code:
                out.append("```")
                in_code = False
            section = line.strip()
            out += ["", f"**{section}**", ""]
            i += 2
            continue
        if section in LIST_SECTIONS and line.strip():
            out.append(f"  {line.strip()}" if line.startswith(" ") else f"- `{line.strip()}`  ")
            i += 1
            continue
        is_code = line.startswith((">>>", "...")) or (in_code and line.strip())
        if is_code and not in_code:
            out.append("```python")
            in_code = True
        elif not is_code and in_code:
            out.append("```")
            in_code = False
        out.append(line)
        i += 1
    if in_code:
        out.append("```")
    return "\n".join(out).strip()


def page() -> str:
    listed = [n for names in GROUPS.values() for n in names]
    missing = sorted(set(fcvr_vtk.__all__) - set(listed) - {"__version__"})
    if missing:
        raise SystemExit(f"api_page.py: public names not in GROUPS: {', '.join(missing)}")
    parts = [HEADER]
    for title, names in GROUPS.items():
        parts.append(f"## {title}\n")
        for name in names:
            obj = getattr(fcvr_vtk, name)
            kind = "class" if inspect.isclass(obj) else "function"
            parts.append(f"### `{_signature(name, obj)}`\n\n*{kind}*\n\n{_body(inspect.getdoc(obj) or '')}\n")
    return "\n".join(parts)


def main(argv: list[str]) -> int:
    text = page()
    if "--check" in argv:
        if not PAGE.is_file() or PAGE.read_text(encoding="utf-8") != text:
            print("docs/api.md is out of date: run python docs/api_page.py", file=sys.stderr)
            return 1
        return 0
    PAGE.write_text(text, encoding="utf-8")
    print(f"wrote {PAGE}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
