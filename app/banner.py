"""A banner above the view for what the user should know: loader warnings (uneven spacing,
skipped files, resampling), renderer warnings (a shader fallback, an isovalue outside the data)
and errors (a file that could not be opened). Each source sets its own messages; the banner
shows them all, coloured by the most severe, until the user dismisses it or they change."""

from __future__ import annotations

from PySide6 import QtCore, QtWidgets

LEVELS = ("info", "warning", "error")
_COLOURS = {"info": "#dbe9f6", "warning": "#fff1c2", "error": "#f8d0d0"}


class Banner(QtWidgets.QFrame):
    def __init__(self, parent=None) -> None:
        super().__init__(parent)
        self.setObjectName("banner")
        self.label = QtWidgets.QLabel()
        self.label.setWordWrap(True)
        self.label.setTextInteractionFlags(QtCore.Qt.TextInteractionFlag.TextSelectableByMouse)
        close = QtWidgets.QToolButton()
        close.setText("✕")
        close.setToolTip("Dismiss")
        close.setAutoRaise(True)
        close.clicked.connect(self.hide)
        layout = QtWidgets.QHBoxLayout(self)
        layout.setContentsMargins(8, 4, 4, 4)
        layout.addWidget(self.label, 1)
        layout.addWidget(close, 0, QtCore.Qt.AlignmentFlag.AlignTop)
        self._messages: dict[str, tuple[str, list[str]]] = {}
        self.hide()

    def set_messages(self, source: str, messages: list[str], level: str = "warning") -> None:
        """Replace ``source``'s messages (none: its part disappears)."""
        if level not in LEVELS:
            raise ValueError(f"level must be one of {LEVELS}, got {level!r}")
        previous = self._messages.get(source)
        if messages:
            self._messages[source] = (level, list(messages))
        else:
            self._messages.pop(source, None)
        if self._messages.get(source) != previous:
            self._refresh()

    def messages(self) -> list[str]:
        return [m for _, ms in self._messages.values() for m in ms]

    def level(self) -> str:
        levels = [level for level, _ in self._messages.values()]
        return max(levels, key=LEVELS.index) if levels else "info"

    def _refresh(self) -> None:
        lines = self.messages()
        self.label.setText("\n".join(lines))
        self.setStyleSheet(
            f"#banner {{ background: {_COLOURS[self.level()]}; border-bottom: 1px solid #999; }}"
            " #banner QLabel { color: black; }"
        )
        self.setVisible(bool(lines))
