"""The DICOM series chooser: a folder with several series asks which one to open.

One row per series (description, modality, slice count, dimensions, what it is); the series
the loader would open by default (:meth:`fcvr_vtk.io.DicomScan.select`) is preselected; series
that are not 3-D volumes (one slice, colour) are listed but cannot be chosen.
"""

from __future__ import annotations

from PySide6 import QtCore, QtWidgets

from fcvr_vtk.io import DicomScan, SeriesInfo

COLUMNS = ("Description", "Modality", "Slices", "Dimensions", "Kind")


def series_row(series: SeriesInfo) -> tuple[str, ...]:
    nx, ny, nz = series.dims
    return (
        series.description or "(no description)",
        series.modality or "?",
        str(series.slices),
        f"{nx} × {ny} × {nz}",
        series.kind if series.is_volume else f"{series.kind} (not a 3-D volume)",
    )


class SeriesChooser(QtWidgets.QDialog):
    """``chosen()`` is the selected series once the dialog is accepted."""

    def __init__(self, scan: DicomScan, default: SeriesInfo, parent=None) -> None:
        super().__init__(parent)
        self.setWindowTitle("Choose a series")
        self.scan = scan
        self.table = QtWidgets.QTableWidget(len(scan.series), len(COLUMNS))
        self.table.setHorizontalHeaderLabels(COLUMNS)
        self.table.setSelectionBehavior(QtWidgets.QAbstractItemView.SelectionBehavior.SelectRows)
        self.table.setSelectionMode(QtWidgets.QAbstractItemView.SelectionMode.SingleSelection)
        self.table.setEditTriggers(QtWidgets.QAbstractItemView.EditTrigger.NoEditTriggers)
        self.table.verticalHeader().hide()
        for row, series in enumerate(scan.series):
            for col, text in enumerate(series_row(series)):
                item = QtWidgets.QTableWidgetItem(text)
                if not series.is_volume:
                    item.setFlags(item.flags() & ~QtCore.Qt.ItemFlag.ItemIsEnabled)
                self.table.setItem(row, col, item)
        self.table.resizeColumnsToContents()
        self.table.selectRow(scan.series.index(default))
        self.table.doubleClicked.connect(self.accept)
        buttons = QtWidgets.QDialogButtonBox(
            QtWidgets.QDialogButtonBox.StandardButton.Open
            | QtWidgets.QDialogButtonBox.StandardButton.Cancel
        )
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        layout = QtWidgets.QVBoxLayout(self)
        layout.addWidget(QtWidgets.QLabel(f"This folder holds {len(scan.series)} series:"))
        layout.addWidget(self.table)
        layout.addWidget(buttons)
        self.resize(720, 320)

    def rows(self) -> list[tuple[str, ...]]:
        """The table's text, row by row."""
        return [
            tuple(self.table.item(r, c).text() for c in range(len(COLUMNS)))
            for r in range(self.table.rowCount())
        ]

    def chosen(self) -> SeriesInfo:
        return self.scan.series[self.table.currentRow()]
