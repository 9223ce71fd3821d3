"""What a DICOM object is — an image series worth opening, or something derived from one — from
its Modality (0008,0060), SOP Class UID (0008,0016) and Image Type (0008,0008).

A folder from a hospital export or a research archive holds, next to the images, segmentations
(SEG), RT structure sets, doses and plans, presentation states, secondary captures (screenshots,
reports rendered as pixels) and localizers (scouts). Several of these are larger than the image
series itself (a 512x512x3 SEG beats a small MR series by voxel count), so the default series is
chosen by kind first, then by size (:func:`rank`).
"""

from __future__ import annotations

__all__ = ["IMAGE_MODALITIES", "object_kind", "rank", "describe_without_pixels"]

#: modalities whose series are the patient images a user opens by default
IMAGE_MODALITIES = frozenset({"CT", "MR", "PT", "NM", "US"})

#: SOP Class UID prefix -> what the object is (the first matching prefix wins)
_SOP_CLASSES = (
    ("1.2.840.10008.5.1.4.1.1.66.4", "segmentation"),
    ("1.2.840.10008.5.1.4.1.1.481.1", "RT image"),
    ("1.2.840.10008.5.1.4.1.1.481.2", "RT dose"),
    ("1.2.840.10008.5.1.4.1.1.481.3", "RT structure set"),
    ("1.2.840.10008.5.1.4.1.1.481.5", "RT plan"),
    ("1.2.840.10008.5.1.4.1.1.481.", "RT object"),
    ("1.2.840.10008.5.1.4.1.1.11.", "presentation state"),
    ("1.2.840.10008.5.1.4.1.1.7", "secondary capture"),
    ("1.2.840.10008.5.1.4.1.1.88.", "structured report"),
    ("1.2.840.10008.5.1.4.1.1.104.", "encapsulated document"),
    ("1.2.840.10008.5.1.4.1.1.66", "registration or spatial object"),
)

#: Modality -> what the object is, for files whose SOP class says nothing more specific
_MODALITIES = {
    "SEG": "segmentation",
    "RTDOSE": "RT dose",
    "RTSTRUCT": "RT structure set",
    "RTPLAN": "RT plan",
    "RTIMAGE": "RT image",
    "RTRECORD": "RT treatment record",
    "PR": "presentation state",
    "SR": "structured report",
    "KO": "key object selection",
    "REG": "registration",
    "DOC": "encapsulated document",
}


def object_kind(modality: str, sop_class: str = "", image_type: str = "") -> str:
    """``"image"`` for a patient image (any modality, CT, MR, ... or one fcvr does not know),
    else what the object is: ``"segmentation"``, ``"RT dose"``, ``"localizer"``, ...

    Image Type values LOCALIZER or SCOUT mark a localizer; ``"image"`` includes modalities
    outside :data:`IMAGE_MODALITIES` (OT, XA, ...): :func:`rank` puts them after those.
    """
    for prefix, kind in _SOP_CLASSES:
        if sop_class.startswith(prefix):
            return kind
    if modality in _MODALITIES:
        return _MODALITIES[modality]
    if {"LOCALIZER", "SCOUT"} & {v.strip().upper() for v in image_type.split("\\")}:
        return "localizer"
    return "image"


def rank(kind: str, modality: str) -> int:
    """Preference when a folder is opened without naming a series: 2 for an image of a patient
    imaging modality (CT, MR, PT, NM, US), 1 for another image (OT, XA, no modality), 0 for a
    derived object (SEG, RT dose, secondary capture, localizer, ...)."""
    if kind != "image":
        return 0
    return 2 if modality in IMAGE_MODALITIES else 1


def describe_without_pixels(head: bytes) -> str:
    """What a DICOM file without Pixel Data is, from its raw bytes (GDCM will not open it): e.g.
    ``"an RT structure set (RTSTRUCT)"``; "" when its Modality cannot be found.

    Only the two tags needed are looked for (explicit or implicit VR little endian).
    """
    modality = _raw_value(head, b"\x08\x00\x60\x00").upper()
    sop_class = _raw_value(head, b"\x08\x00\x16\x00")
    kind = object_kind(modality, sop_class)
    if kind == "image":
        return ""
    article = "an" if kind[0] in "aeiouAEIOUR" else "a"
    return f"{article} {kind}" + (f" ({modality})" if modality else "")


def _raw_value(head: bytes, tag: bytes) -> str:
    """The text of ``tag``'s first element in ``head``; "" when absent or implausible."""
    at = head.find(tag)
    if at < 0:
        return ""
    after = head[at + 4 : at + 8]
    # explicit VR: 2-byte VR and 2-byte length; implicit VR: 4-byte length
    length = int.from_bytes(after[2:4] if after[:2].isalpha() else after, "little")
    if not 0 < length <= 64:
        return ""
    return head[at + 8 : at + 8 + length].decode("ascii", "replace").strip(" \x00")
