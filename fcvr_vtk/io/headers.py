"""Header checks fcvr makes itself before ITK or VTK reads a file, for what those libraries would
block on, crash on or replace silently:

- NRRD / MetaImage headers that name detached data files: each must be a regular file (ITK
  blocks forever reading a FIFO);
- NRRD and MetaImage geometry fields: ITK reads ``space origin: (nan,nan,nan)``, ``spacings: nan
  1 1`` and MetaImage's ``Offset = nan 0 0`` as 0 or 1 without a word;
- VTK XML image data: VTK's XML parser recurses once per nested element and crashes the process
  on deep nesting, and reads ``Origin="nan 0 0"`` as 0. The XML is streamed through expat here
  first (up to the appended raw data), with a depth limit, and the ``ImageData`` element's
  geometry attributes are checked.
"""

from __future__ import annotations

import math
from pathlib import Path
from xml.parsers import expat

from ..errors import VolumeLoadError

__all__ = ["check_data_files", "check_header_geometry", "vti_image_attributes"]

#: bytes of a text header read at most (NRRD and MetaImage headers are a few KiB)
HEADER_BYTES = 1 << 20

#: deepest element nesting accepted in a .vti (a valid file nests 5-7 levels)
MAX_XML_DEPTH = 32

#: most data files a NRRD/MetaImage header may name (one per slice in practice)
MAX_DATA_FILES = 100_000

#: MetaImage fields that place the voxels (MetaIO accepts any of the synonyms)
_METAIMAGE_GEOMETRY = (
    "Offset", "Origin", "Position", "ElementSpacing", "TransformMatrix", "Rotation", "Orientation",
)  # fmt: skip


def _header_lines(path: Path) -> list[str]:
    with open(path, "rb") as f:
        return f.read(HEADER_BYTES).decode("latin-1").splitlines()


def _fields(path: Path, kind: str) -> list[tuple[str, str, int]]:
    """(key, value, line number) of the header's fields up to its end: NRRD ``key: value`` up to
    the blank line, MetaImage ``Key = value`` up to ``ElementDataFile``."""
    out = []
    sep = ":" if kind == "NRRD" else "="
    for n, line in enumerate(_header_lines(path)):
        if kind == "NRRD" and not line.strip():
            break
        key, found, value = line.partition(sep)
        if found and not (kind == "NRRD" and value.startswith("=")):  # NRRD key/value pairs: ":="
            out.append((key.strip(), value.strip(), n))
            if kind == "MetaImage" and key.strip() == "ElementDataFile":
                break
    return out


def _data_file_names(path: Path, value: str, following: list[str]) -> list[str]:
    """The file names a NRRD ``data file`` / MetaImage ``ElementDataFile`` value stands for: one
    name, ``LIST`` (the names follow, one per line) or ``pattern first last step``."""
    words = value.split()
    if words and words[0].upper() == "LIST":
        return [line.strip() for line in following if line.strip()]
    if len(words) >= 4 and "%" in words[0]:
        try:
            first, last, step = (int(w) for w in words[1:4])
            numbers = range(first, last + (1 if step > 0 else -1), step)
            if len(numbers) > MAX_DATA_FILES:
                raise VolumeLoadError(
                    path, f"its header names {len(numbers)} data files (at most {MAX_DATA_FILES})"
                )
            return [words[0] % i for i in numbers]
        except (ValueError, TypeError):
            return []  # not a pattern ITK can expand either; it says so itself
    return [value]


def check_data_files(path: Path, kind: str) -> None:
    """Refuse a NRRD or MetaImage header whose detached data files are missing or not regular
    files (a FIFO, a device, a folder)."""
    if kind not in ("NRRD", "MetaImage"):
        return
    keys = ("data file", "datafile") if kind == "NRRD" else ("elementdatafile",)
    lines = _header_lines(path)
    for key, value, n in _fields(path, kind):
        if key.lower() in keys:
            if value.upper() == "LOCAL":
                return
            for name in _data_file_names(path, value, lines[n + 1 :]):
                target = path.parent / name
                if not target.is_file():
                    state = "not a regular file (a device, pipe or folder)" if target.exists() else "missing"
                    raise VolumeLoadError(path, f"the data file its header names, {name}, is {state}")
            return


def _finite(words: list[str]) -> bool:
    try:
        return bool(words) and all(math.isfinite(float(w)) for w in words)
    except ValueError:
        return False


def _nrrd_geometry_ok(key: str, value: str, kinds: list[str]) -> bool:
    if key == "space origin":
        return _finite(value.strip("() ").split(","))
    if key == "space directions":  # "none" marks a non-spatial axis; a zero vector places nothing
        vectors = [v.strip("()").split(",") for v in value.split() if v != "none"]
        return all(_finite(v) and any(float(x) != 0 for x in v) for v in vectors)
    # spacings: "nan" is NRRD's "no spacing", fine on an axis that is not a spatial (domain) one
    words = value.split()
    spatial = [k in ("domain", "space") for k in kinds] if kinds else [True] * len(words)
    return all(_finite([w]) for w, s in zip(words, spatial, strict=False) if s)


def check_header_geometry(path: Path, kind: str) -> None:
    """Refuse NRRD or MetaImage geometry fields that are not finite numbers, and NRRD space
    directions of length 0."""
    if kind == "MetaImage":
        fields = _fields(path, kind)
        bad = [(k, v) for k, v, _ in fields if k in _METAIMAGE_GEOMETRY and not _finite(v.split())]
    elif kind == "NRRD":
        fields = {k.lower(): v for k, v, _ in _fields(path, kind)}
        kinds = fields.get("kinds", "").split()
        bad = [
            (k, fields[k])
            for k in ("space origin", "space directions", "spacings")
            if k in fields and not _nrrd_geometry_ok(k, fields[k], kinds)
        ]
    else:
        return
    if bad:
        key, value = bad[0]
        raise VolumeLoadError(path, f"invalid geometry: {key}: {value} (not finite, or zero)")


class _AppendedData(Exception):
    """The raw appended data starts: the XML part of the file is over."""


def vti_image_attributes(path: Path) -> dict[str, str]:
    """The attributes of a .vti's ``ImageData`` element, after streaming its XML through expat
    with a depth limit (refused deeper than :data:`MAX_XML_DEPTH`), without DTDs (a VTK file has
    none; entity expansion is refused), up to the appended data; their geometry values
    (``Origin``, ``Spacing``, ``Direction``) must be finite numbers."""
    parser = expat.ParserCreate()
    depth = 0
    image: dict[str, str] = {}

    def start(name: str, attributes: dict[str, str]) -> None:
        nonlocal depth
        depth += 1
        if depth > MAX_XML_DEPTH:
            raise VolumeLoadError(
                path, f"corrupt VTK XML image file: elements nested over {MAX_XML_DEPTH} deep"
            )
        if name == "ImageData":
            image.update(attributes)
        elif name == "AppendedData":
            raise _AppendedData

    def end(_name: str) -> None:
        nonlocal depth
        depth -= 1

    def doctype(*_args) -> None:
        raise VolumeLoadError(path, "corrupt VTK XML image file: it declares a DTD (VTK files have none)")

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parser.StartDoctypeDeclHandler = doctype
    try:
        with open(path, "rb") as f:
            while chunk := f.read(1 << 20):
                parser.Parse(chunk, False)
        parser.Parse(b"", True)
    except _AppendedData:
        pass
    except expat.ExpatError as exc:
        raise VolumeLoadError(
            path,
            f"truncated or corrupt VTK XML image file: {expat.ErrorString(exc.code)} at line "
            f"{exc.lineno}",
        ) from None
    for key, count in (("Origin", 3), ("Spacing", 3), ("Direction", 9)):
        if key in image:
            try:
                numbers = [float(w) for w in image[key].split()]
            except ValueError:
                numbers = []
            if len(numbers) != count or not all(math.isfinite(x) for x in numbers):
                raise VolumeLoadError(
                    path, f'invalid geometry: {key}="{image[key]}" (not {count} finite numbers)'
                )
    return image
