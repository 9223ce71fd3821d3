"""Rendering speed without VTK or Qt: the time-critical controller (:mod:`.controller`), the
importance map of image-space adaptive sampling (:mod:`.importance`) and its statistics
against a reference (:mod:`.statistics`). The renderer applies them (``fcvr_vtk.render``)."""

from .controller import ControllerLimits, Decision, FrameLoop, TimeCriticalController
from .importance import ImportanceMap, dilate, dilate_motion, important_pixels
from .statistics import AdaptiveStats, adaptive_stats, classify_rays

__all__ = [
    "AdaptiveStats",
    "ControllerLimits",
    "Decision",
    "FrameLoop",
    "ImportanceMap",
    "TimeCriticalController",
    "adaptive_stats",
    "classify_rays",
    "dilate",
    "dilate_motion",
    "important_pixels",
]
