"""An independent reference for suggestive contours: closed-form curvature of parametric
surfaces, no mesh, no volume.

For a surface with an orthogonal parametrisation P(a, b), unit tangents e_a, e_b along which
the normal curvatures are principal (κ_a, κ_b, positive where convex), the radial curvature for
a view vector v is κ_r = (κ_a (w·e_a)² + κ_b (w·e_b)²) / |w|², w = v − (n·v) n (DeCarlo et al.
2003). Its derivative along ŵ comes from finite differences of κ_r on the parameter grid:
D_ŵ κ_r = (ŵ·e_a) ∂_a κ_r / |P_a| + (ŵ·e_b) ∂_b κ_r / |P_b|. Suggestive contours are the zeros
of κ_r with D_ŵ κ_r > 0 on the front-facing surface.
"""

from __future__ import annotations

import dataclasses

import numpy as np


@dataclasses.dataclass
class Patch:
    """A parametric surface sampled on a grid: every array is (A, B, ...)."""

    points: np.ndarray
    normal: np.ndarray
    e_a: np.ndarray
    e_b: np.ndarray
    k_a: np.ndarray
    k_b: np.ndarray
    len_a: np.ndarray  # |∂P/∂a|
    len_b: np.ndarray
    da: float
    db: float
    periodic_b: bool = True


def torus(major: float, minor: float, n_u: int = 1800, n_t: int = 900) -> Patch:
    """The torus about z: P = ((R + r cos t) cos u, (R + r cos t) sin u, r sin t)."""
    u, t = np.meshgrid(
        np.linspace(0, 2 * np.pi, n_u, endpoint=False),
        np.linspace(0, 2 * np.pi, n_t, endpoint=False),
        indexing="ij",
    )
    cu, su, ct, st = np.cos(u), np.sin(u), np.cos(t), np.sin(t)
    ring = major + minor * ct
    return Patch(
        points=np.stack([ring * cu, ring * su, minor * st], -1),
        normal=np.stack([ct * cu, ct * su, st], -1),
        e_a=np.stack([-su, cu, 0 * u], -1),
        e_b=np.stack([-st * cu, -st * su, ct], -1),
        k_a=ct / ring,
        k_b=np.full(u.shape, 1.0 / minor),
        len_a=ring,
        len_b=np.full(u.shape, minor),
        da=2 * np.pi / n_u,
        db=2 * np.pi / n_t,
    )


def wavy_cylinder(
    mean: float, amplitude: float, period: float, z_range, n_u: int = 1800, n_z: int = 900
) -> Patch:
    """The surface of revolution ρ(z) = mean + amplitude cos(2π z / period) about z."""
    u, z = np.meshgrid(
        np.linspace(0, 2 * np.pi, n_u, endpoint=False), np.linspace(*z_range, n_z), indexing="ij"
    )
    k = 2 * np.pi / period
    rho = mean + amplitude * np.cos(k * z)
    d1 = -amplitude * k * np.sin(k * z)
    d2 = -amplitude * k * k * np.cos(k * z)
    q = np.sqrt(1 + d1 * d1)
    cu, su = np.cos(u), np.sin(u)
    return Patch(
        points=np.stack([rho * cu, rho * su, z], -1),
        normal=np.stack([cu / q, su / q, -d1 / q], -1),
        e_a=np.stack([-su, cu, 0 * u], -1),
        e_b=np.stack([d1 * cu / q, d1 * su / q, 1 / q], -1),
        k_a=1 / (rho * q),
        k_b=-d2 / q**3,
        len_a=rho,
        len_b=q,
        da=2 * np.pi / n_u,
        db=float(z[0, 1] - z[0, 0]),
        periodic_b=False,
    )


def _dot(x, y):
    return (x * y).sum(-1)


def suggestive(patch: Patch, eye, min_angle_deg: float):
    """Points of κ_r = 0 on the grid's edges (linear interpolation) with their n·v and
    D_ŵ κ_r (1/mm²): (points (m, 3), nv (m,), dwkr (m,)) for ``eye`` (a lines ``Eye``); only
    points with n·v ≥ sin(``min_angle_deg``) are returned."""
    p = patch.points
    if eye.parallel:
        v = np.broadcast_to(-np.asarray(eye.direction, float), p.shape)
    else:
        v = np.asarray(eye.position, float) - p
        v = v / np.linalg.norm(v, axis=-1, keepdims=True)
    nv = _dot(v, patch.normal)
    w = v - nv[..., None] * patch.normal
    ww = _dot(w, w)
    wa, wb = _dot(w, patch.e_a), _dot(w, patch.e_b)
    kr = (patch.k_a * wa**2 + patch.k_b * wb**2) / ww
    g_a = (np.roll(kr, -1, 0) - np.roll(kr, 1, 0)) / (2 * patch.da)
    if patch.periodic_b:
        g_b = (np.roll(kr, -1, 1) - np.roll(kr, 1, 1)) / (2 * patch.db)
    else:
        g_b = np.gradient(kr, patch.db, axis=1)
    norm_w = np.sqrt(ww)
    dwkr = (wa / norm_w) * g_a / patch.len_a + (wb / norm_w) * g_b / patch.len_b
    out = []
    for axis in (0, 1):
        nxt = lambda x: np.roll(x, -1, axis)  # noqa: E731
        cross = (kr >= 0) != (nxt(kr) >= 0)
        if axis == 1 and not patch.periodic_b:
            cross[:, -1] = False
        t = np.where(cross, kr / np.where(cross, kr - nxt(kr), 1), 0)[cross]
        lerp = lambda x: x[cross] + (t[:, None] if x.ndim == 3 else t) * (nxt(x)[cross] - x[cross])  # noqa: E731
        out.append((lerp(p), lerp(nv), lerp(dwkr)))
    points, nvs, dws = (np.concatenate(parts) for parts in zip(*out))
    keep = nvs >= np.sin(np.radians(min_angle_deg))
    return points[keep], nvs[keep], dws[keep]
