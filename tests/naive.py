"""Slow, obviously correct reference implementations that castline is tested against."""

import numpy as np


def classic_color(p, n, eye_point, lights, ambient, ka, kd, ks, spec, eye_direction=None):
    """The note's model for one point, written straight from CONVENTIONS.md.

    ``lights`` is a list of (unit direction to the light, rgb); returns rgb clamped to [0, 1].
    """
    e = eye_direction if eye_direction is not None else (eye_point - p) / np.linalg.norm(eye_point - p)
    color = np.asarray(ka) * ambient
    for l, le in lights:
        nl, ne = np.dot(n, l), np.dot(n, e)
        if nl > 0 and ne > 0:
            nn = n
        elif nl < 0 and ne < 0:
            nn = -n
        else:
            continue
        nl = np.dot(nn, l)
        r = 2 * nl * nn - l
        re = min(np.dot(r, e), 1.0)
        color = color + np.asarray(kd) * le * nl
        if re > 0:
            color = color + np.asarray(ks) * le * re**spec
    return np.clip(color, 0.0, 1.0)


def ray_sphere(origin, direction, centre, radius):
    """Nearest t >= 0 of ``origin + t direction`` on a sphere, or None."""
    oc = origin - centre
    b = np.dot(oc, direction)
    c = np.dot(oc, oc) - radius * radius
    disc = b * b - c
    if disc < 0:
        return None
    t = -b - np.sqrt(disc)
    return t if t >= 0 else None
