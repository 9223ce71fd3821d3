"""Jupyter: which of PyVista's notebook backends can show a focus + context rendering.

The focus + context shader runs inside VTK's C++ OpenGL renderer. PyVista's ``static`` backend
(a screenshot of the plotter) and the trame ``server``/``trame`` backends (images rendered by the
kernel's VTK and streamed to the browser) show it. The client-side backends ``client`` and
``html`` export the scene graph to vtk.js in the browser, which knows nothing of our shader
replacements: they would show an empty or plain volume. :func:`server_side_backend` turns such a
plotter to server rendering (``server`` when trame is installed, else ``static``) and says so.
"""

from __future__ import annotations

import warnings

__all__ = ["CLIENT_SIDE_BACKENDS", "ClientSideRenderingWarning", "server_side_backend"]

#: PyVista notebook backends that render in the browser with vtk.js
CLIENT_SIDE_BACKENDS = ("client", "html")


class ClientSideRenderingWarning(UserWarning):
    """A plotter was set to render in the browser (vtk.js), which cannot run fcvr's shader."""


def server_side_backend(plotter) -> str | None:
    """Make ``plotter`` render in the kernel if its notebook backend is a client-side one.

    Returns the backend it was switched to (``"server"``, or ``"static"`` without trame), or
    None when nothing had to change. Only this plotter's theme changes, never the global one.
    Passing ``jupyter_backend="client"`` to ``show()`` itself bypasses this check.

    Examples
    --------
    >>> import pyvista as pv
    >>> p = pv.Plotter(off_screen=True)
    >>> server_side_backend(p) is None    # the default backend renders in the kernel
    True
    >>> p.close()
    """
    theme = getattr(plotter, "theme", None)
    backend = getattr(theme, "jupyter_backend", None)
    if backend is None or str(backend).lower() not in CLIENT_SIDE_BACKENDS:
        return None
    for chosen in ("server", "static"):
        try:  # "server" needs trame; "static" (a screenshot) needs only IPython
            theme.jupyter_backend = chosen
            break
        except ImportError:
            continue
    warnings.warn(
        f"jupyter backend {backend!r} renders in the browser with vtk.js, which cannot run the "
        f"focus + context shader; this plotter uses {chosen!r} (rendered in the kernel) instead",
        ClientSideRenderingWarning,
        stacklevel=3,
    )
    return chosen
