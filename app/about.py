"""Help → About: the version, the embedded samples' licences and the OpenGL renderer."""

from __future__ import annotations

import html

import fcvr_vtk
from fcvr_vtk.samples import samples


def gl_renderer(render_window) -> str:
    """The OpenGL vendor, renderer and version strings VTK reports ("" before the first frame)."""
    wanted = ("OpenGL vendor string", "OpenGL renderer string", "OpenGL version string")
    report = render_window.ReportCapabilities() or ""
    return "\n".join(
        line.split(":", 1)[1].strip() for line in report.splitlines() if line.startswith(wanted)
    )


def sample_licences() -> list[tuple[str, str]]:
    """(sample name, its attribution text) of every embedded sample."""
    out = []
    for sample in samples():
        note = sample.path.parent / "ATTRIBUTION.txt"
        out.append((sample.name, note.read_text(encoding="utf-8").strip() if note.is_file() else ""))
    return out


def about_text(render_window) -> str:
    """Rich text for the About box."""
    esc = html.escape
    parts = [
        f"<h3>fcvr-vtk {esc(fcvr_vtk.__version__)}</h3>",
        "<p>Focus + context direct volume rendering of medical scans, after Corcoran (2012).<br>"
        "Code: BSD-3-Clause.</p>",
        "<p><b>Embedded samples</b></p>",
    ]
    parts += [f"<p><i>{esc(name)}</i>: {esc(text)}</p>" for name, text in sample_licences()]
    renderer = gl_renderer(render_window) or "not known yet (nothing drawn)"
    parts.append(f"<p><b>OpenGL</b><br>{esc(renderer).replace(chr(10), '<br>')}</p>")
    return "".join(parts)
