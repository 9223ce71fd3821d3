"""The metadata panel: what ``fcvr info`` says about the scan shown, and its patient
identifiers behind a Reveal button.

The identifiers (``volume.identity``: name, patient ID, birth date, accession number) are shown
only while the user holds them revealed; they are hidden again when another scan opens and
whenever the window takes a picture of itself (:meth:`MetadataPanel.conceal`), and nothing else
in the window — title, banner, sessions — ever reads them.
"""

from __future__ import annotations

from PySide6 import QtGui, QtWidgets

from fcvr_vtk.cli.info_cmd import describe, report_text

_IDENTITY = (
    ("Name", "name"),
    ("Patient ID", "patient_id"),
    ("Birth date", "birth_date"),
    ("Accession number", "accession_number"),
)
HIDDEN = "hidden"


class MetadataPanel(QtWidgets.QWidget):
    def __init__(self, window) -> None:
        super().__init__()
        self.window_ = window
        self.text = QtWidgets.QPlainTextEdit(readOnly=True)
        self.text.setFont(QtGui.QFontDatabase.systemFont(QtGui.QFontDatabase.SystemFont.FixedFont))
        self.text.setLineWrapMode(QtWidgets.QPlainTextEdit.LineWrapMode.NoWrap)
        self.text.setMinimumHeight(160)
        self.reveal = QtWidgets.QPushButton("Reveal patient identifiers")
        self.reveal.setCheckable(True)
        self.reveal.toggled.connect(self._show_identity)
        self.identity = QtWidgets.QFormLayout()
        self.fields: dict[str, QtWidgets.QLabel] = {}
        for label, key in _IDENTITY:
            self.fields[key] = QtWidgets.QLabel(HIDDEN)
            self.identity.addRow(label, self.fields[key])
        box = QtWidgets.QGroupBox("Patient")
        inner = QtWidgets.QVBoxLayout(box)
        inner.addLayout(self.identity)
        inner.addWidget(self.reveal)
        layout = QtWidgets.QVBoxLayout(self)
        layout.addWidget(self.text, 1)
        layout.addWidget(box)
        window.volume_changed.connect(self._volume_changed)
        self._volume_changed()

    def _volume_changed(self) -> None:
        volume = self.window_.volume
        self.text.setPlainText(report_text(describe(volume, None)))
        self.reveal.setEnabled(not volume.identity.is_empty())
        self.conceal()

    def conceal(self) -> None:
        """Hide the identifiers (before a screenshot, for another scan)."""
        self.reveal.setChecked(False)
        self._show_identity(False)

    def _show_identity(self, on: bool) -> None:
        identity = self.window_.volume.identity
        for key, label in self.fields.items():
            value = getattr(identity, key)
            label.setText((value or "—") if on else (HIDDEN if value else "—"))
        self.reveal.setText("Hide patient identifiers" if on else "Reveal patient identifiers")
