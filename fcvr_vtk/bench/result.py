"""What a benchmark suite returns: tables and plots as plain data (JSON round-trip)."""

from __future__ import annotations

import dataclasses
from typing import Any


@dataclasses.dataclass
class Table:
    """A table: ``columns`` names the keys of each row, in order."""

    title: str
    columns: list[str]
    rows: list[dict[str, Any]]
    note: str = ""

    @classmethod
    def of_rows(cls, title: str, rows: list[dict[str, Any]], note: str = "") -> Table:
        """A table whose columns are the keys of its first row (a lone ``dataset`` column when
        there are no rows, so the report still draws a well-formed table)."""
        return cls(title, list(rows[0]) if rows else ["dataset"], rows, note)


@dataclasses.dataclass
class Series:
    label: str
    x: list[float]
    y: list[float]


@dataclasses.dataclass
class Plot:
    """A line/scatter plot drawn to ``benchmarks/<suite>_<name>.png``."""

    name: str
    title: str
    xlabel: str
    ylabel: str
    series: list[Series]
    logx: bool = False
    logy: bool = False


@dataclasses.dataclass
class Image:
    """A picture the suite drew itself, written to ``benchmarks/<suite>_<name>.png``; the JSON
    keeps its name and caption only (the PNG is not regenerated from it)."""

    name: str
    caption: str
    png: bytes = dataclasses.field(default=b"", repr=False)


@dataclasses.dataclass
class SuiteResult:
    suite: str
    summary: str
    tables: list[Table]
    plots: list[Plot] = dataclasses.field(default_factory=list)
    images: list[Image] = dataclasses.field(default_factory=list)
    machine: dict[str, Any] = dataclasses.field(default_factory=dict)
    quick: bool = False
    date: str = ""

    def to_dict(self) -> dict[str, Any]:
        d = dataclasses.asdict(self)
        d["images"] = [{"name": i.name, "caption": i.caption} for i in self.images]
        return d

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> SuiteResult:
        tables = [Table(**t) for t in d.get("tables", [])]
        plots = [
            Plot(**{**p, "series": [Series(**s) for s in p["series"]]}) for p in d.get("plots", [])
        ]
        return cls(
            suite=d["suite"],
            summary=d.get("summary", ""),
            tables=tables,
            plots=plots,
            images=[Image(**i) for i in d.get("images", [])],
            machine=d.get("machine", {}),
            quick=d.get("quick", False),
            date=d.get("date", ""),
        )
