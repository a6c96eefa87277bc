"""Key paths into a scene's dictionary: ``"objects[0].material.shininess"`` as
``("objects", 0, "material", "shininess")``, the way the library's messages name keys."""

from __future__ import annotations

import re
from typing import Any, Union

Step = Union[str, int]
KeyPath = tuple[Step, ...]

_STEP = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)|\[(-?\d+)\]")


def parse(path: str) -> KeyPath:
    """``"lights[1].attenuation.radius"`` -> ``("lights", 1, "attenuation", "radius")``."""
    steps: list[Step] = []
    at = 0
    while at < len(path):
        if steps and path[at] == "." and not path.startswith("[", at + 1):
            at += 1
        match = _STEP.match(path, at)
        if match is None or (match.group(1) and steps and path[at - 1] != "."):
            raise ValueError(f"{path!r} is not a key path such as 'objects[0].material.ks'")
        steps.append(match.group(1) if match.group(1) else int(match.group(2)))
        at = match.end()
    if not steps or not isinstance(steps[0], str):
        raise ValueError(f"{path!r} is not a key path such as 'objects[0].material.ks'")
    return tuple(steps)


def text(path: KeyPath) -> str:
    """The inverse of :func:`parse`."""
    out = ""
    for step in path:
        out += f"[{step}]" if isinstance(step, int) else (f".{step}" if out else step)
    return out


def lookup(data: Any, path: KeyPath) -> Any:
    """The value at ``path`` (``KeyError``/``IndexError`` naming the path where it is not)."""
    for depth, step in enumerate(path):
        try:
            data = data[step]
        except (KeyError, IndexError, TypeError):
            raise KeyError(f"the scene has no {text(path[: depth + 1])}") from None
    return data


def assign(data: Any, path: KeyPath, value: Any) -> None:
    """Sets the value at ``path``, making the tables on the way (not list items)."""
    for depth, step in enumerate(path[:-1]):
        if isinstance(step, str) and isinstance(data, dict) and step not in data:
            data[step] = {}
        try:
            data = data[step]
        except (KeyError, IndexError, TypeError):
            raise KeyError(f"the scene has no {text(path[: depth + 1])}") from None
    last = path[-1]
    if isinstance(last, int):
        if not isinstance(data, list) or not -len(data) <= last < len(data):
            raise KeyError(f"the scene has no {text(path)}")
    elif not isinstance(data, dict):
        raise KeyError(f"{text(path[:-1])} is not a table")
    data[last] = value
