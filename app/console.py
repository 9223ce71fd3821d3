"""The Python console dock: qtconsole's Jupyter widget on an in-process IPython kernel (what
napari uses), with history, multi-line input, completion and rich output.

Its namespace holds the live objects of the window: ``scene`` (editing it updates the view and
every panel, which observe it), ``volume``, ``plotter`` (the pyvista view: any PyVista call
works), ``handle`` (the focus + context in it), and ``fc`` (fcvr_vtk), ``pv`` (pyvista),
``np`` (numpy). The kernel runs on the GUI thread, so code typed here may call VTK and Qt.
"""

from __future__ import annotations

import os
from typing import Any

os.environ.setdefault("QT_API", "pyside6")  # qtconsole's qtpy: the Qt binding the window uses
os.environ.setdefault("PYDEVD_DISABLE_FILE_VALIDATION", "1")  # ipykernel debugger start-up noise

from PySide6 import QtWidgets  # noqa: E402

__all__ = ["PythonConsole", "console_namespace"]

BANNER = (
    "fcvr-vtk console: scene, volume, plotter, handle; fc = fcvr_vtk, pv = pyvista, np = numpy\n"
    "e.g. scene.focus.iso = 300   ·   scene.style.edges = 'canny'   ·   plotter.add_mesh(pv.Sphere(20))\n"
)


def console_namespace(scene, volume, plotter, handle) -> dict[str, Any]:
    import numpy as np
    import pyvista as pv

    import fcvr_vtk as fc

    return {
        "scene": scene, "volume": volume, "plotter": plotter, "handle": handle,
        "fc": fc, "pv": pv, "np": np,
    }


class PythonConsole(QtWidgets.QWidget):
    """The console widget. The kernel starts when the console is first shown or used (a
    window whose console stays closed runs none); :meth:`execute` runs code as if typed."""

    def __init__(self, namespace: dict[str, Any], parent=None) -> None:
        super().__init__(parent)
        self._initial = namespace
        self.kernel_manager = self.client = self.widget = None
        self.setLayout(QtWidgets.QVBoxLayout())
        self.layout().setContentsMargins(0, 0, 0, 0)

    def start(self) -> None:
        """Start the kernel and the console widget (once)."""
        if self.widget is not None:
            return
        from qtconsole.inprocess import QtInProcessKernelManager
        from qtconsole.rich_jupyter_widget import RichJupyterWidget

        self.kernel_manager = QtInProcessKernelManager()
        self.kernel_manager.start_kernel(show_banner=False)
        kernel = self.kernel_manager.kernel
        kernel.gui = "qt"
        kernel.shell.push(self._initial)
        self.client = self.kernel_manager.client()
        self.client.start_channels()
        self.widget = RichJupyterWidget()
        self.widget.banner = BANNER
        self.widget.kernel_manager = self.kernel_manager
        self.widget.kernel_client = self.client
        self.layout().addWidget(self.widget)

    def showEvent(self, event) -> None:  # noqa: N802 (Qt name)
        self.start()
        super().showEvent(event)

    @property
    def namespace(self) -> dict[str, Any]:
        """The console's variables (before the kernel starts: the ones it will start with)."""
        return self._initial if self.kernel_manager is None else self.kernel_manager.kernel.shell.user_ns

    def execute(self, source: str) -> None:
        """Run ``source`` in the console, shown as input."""
        self.start()
        self.widget.execute(source)

    def close_panel(self) -> None:
        if self.kernel_manager is not None:
            self.client.stop_channels()
            self.kernel_manager.shutdown_kernel()
            self.kernel_manager = None
