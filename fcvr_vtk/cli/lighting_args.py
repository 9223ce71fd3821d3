"""Command-line flags for the scene's ``lighting`` section (light, focus shadows, context AO)."""

from __future__ import annotations

import argparse

from ..scene import AO_NEIGHBOURHOODS, LIGHT_TYPES, Lighting, Scene, light_direction
from .values import number, scene_value

__all__ = ["add_lighting_arguments", "apply_lighting"]

#: flag destination -> lighting field, for the flags that set one field as given
_FIELDS = {
    "light": "light",
    "light_distance": "distance",
    "shadow_step": "shadow_step",
    "shadow_quality": "shadow_quality",
    "shadow_transition": "shadow_transition",
    "ao_neighbours": "ao_neighbours",
    "ao_radius": "ao_radius",
    "ao_darkening": "ao_darkening",
    "ao_opacity": "ao_opacity",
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
    g.add_argument(
        "--light-distance",
        type=scene_value(Lighting, "distance"),
        metavar="MM",
        help="point light: mm from the centre",
    )
    g.add_argument(
        "--shadow-step",
        type=scene_value(Lighting, "shadow_step"),
        metavar="VOX",
        help="shadow-ray step in voxels",
    )
    g.add_argument(
        "--shadow-quality",
        type=scene_value(Lighting, "shadow_quality"),
        metavar="Q",
        help="adaptive-sampling band, 0-1 of the range",
    )
    g.add_argument(
        "--shadow-transition",
        type=scene_value(Lighting, "shadow_transition"),
        metavar="N",
        help="surface entries for a full shadow (1: hard shadows)",
    )
    g.add_argument(
        "--no-shadow-jitter", action="store_true", help="start every shadow ray at the same offset"
    )
    g.add_argument(
        "--ao-neighbours", type=int, choices=AO_NEIGHBOURHOODS, help="occlusion neighbourhood"
    )
    g.add_argument(
        "--ao-radius",
        type=scene_value(Lighting, "ao_radius"),
        metavar="VOX",
        help="occlusion neighbour distance",
    )
    g.add_argument(
        "--ao-darkening",
        type=scene_value(Lighting, "ao_darkening"),
        metavar="W",
        help="occlusion darkening weight",
    )
    g.add_argument(
        "--ao-opacity",
        type=scene_value(Lighting, "ao_opacity"),
        metavar="W",
        help="occlusion opacity weight",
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
