"""Command-line flags for the scene's ``lighting`` section (light, focus shadows, context AO)."""

from __future__ import annotations

import argparse

from ..scene import AO_NEIGHBOURHOODS, LIGHT_TYPES, Lighting, Scene, light_direction
from .values import number, scene_value

__all__ = ["add_lighting_arguments", "apply_lighting"]

#: the flags that set one numeric lighting field as given: flag, field, metavar, help
_NUMBERS = (
    ("--light-distance", "distance", "MM", "point light: mm from the centre"),
    ("--shadow-step", "shadow_step", "VOX", "shadow-ray step in voxels"),
    ("--shadow-quality", "shadow_quality", "Q", "adaptive-sampling band, 0-1 of the range"),
    (
        "--shadow-transition",
        "shadow_transition",
        "N",
        "surface entries for a full shadow (1: hard shadows)",
    ),
    ("--ao-radius", "ao_radius", "VOX", "occlusion neighbour distance"),
    ("--ao-darkening", "ao_darkening", "W", "occlusion darkening weight"),
    ("--ao-opacity", "ao_opacity", "W", "occlusion opacity weight"),
)

#: flag destination -> lighting field, for the flags that set one field as given
_FIELDS = {
    "light": "light",
    "ao_neighbours": "ao_neighbours",
    **{flag[2:].replace("-", "_"): field for flag, field, _, _ in _NUMBERS},
}


def add_lighting_arguments(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("lighting (the scene's lighting section)")
    g.add_argument("--shadows", action="store_true", help="ray-cast shadows on the focus")
    g.add_argument("--ao", action="store_true", help="ambient occlusion in the context")
    g.add_argument("--light", choices=LIGHT_TYPES, help="directional (default) or point light")
    light = g.add_mutually_exclusive_group()
    light.add_argument(
        "--light-direction",
        type=number(),
        nargs=3,
        metavar=("X", "Y", "Z"),
        help="towards the light in eye coordinates (x right, y up, z towards the viewer)",
    )
    light.add_argument(
        "--light-angles",
        type=number(),
        nargs=2,
        metavar=("LEFT", "ABOVE"),
        help="the light LEFT degrees left of vertical, ABOVE degrees above the line of sight "
        "(default 16.7 26.6)",
    )
    for flag, field, metavar, text in _NUMBERS:
        g.add_argument(flag, type=scene_value(Lighting, field), metavar=metavar, help=text)
    g.add_argument(
        "--no-shadow-jitter", action="store_true", help="start every shadow ray at the same offset"
    )
    g.add_argument(
        "--ao-neighbours", type=int, choices=AO_NEIGHBOURHOODS, help="occlusion neighbourhood"
    )


def apply_lighting(args: argparse.Namespace, scene: Scene) -> None:
    """Set the given flags on ``scene.lighting`` (a bad value raises ``SceneError``)."""
    lighting = scene.lighting
    if args.shadows:
        lighting.shadows = True
    if args.ao:
        lighting.ao = True
    if args.no_shadow_jitter:
        lighting.shadow_jitter = False
    if args.light_direction is not None:
        lighting.direction = tuple(args.light_direction)
    if args.light_angles is not None:
        lighting.direction = light_direction(*args.light_angles)
    for dest, name in _FIELDS.items():
        value = getattr(args, dest)
        if value is not None:
            setattr(lighting, name, value)
