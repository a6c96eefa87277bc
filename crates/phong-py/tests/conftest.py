"""Shared fixtures: the repository's files, the `phong` binary to compare against, and a PNG
decoder (the tests need no imaging package)."""

from __future__ import annotations

import os
import struct
import subprocess
import zlib
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[3]
ASSETS = ROOT / "assets" / "meshes"


@pytest.fixture(scope="session")
def repo() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def assets() -> Path:
    assert (ASSETS / "teapot.obj").is_file(), f"{ASSETS}: the repository's meshes are missing"
    return ASSETS


@pytest.fixture(scope="session")
def cli() -> Path:
    """The `phong` binary: $PHONG_CLI (scripts/python_test.sh builds it), else built here."""
    given = os.environ.get("PHONG_CLI")
    if given:
        path = Path(given)
    else:
        subprocess.run(["cargo", "build", "-q", "-p", "phong-cli"], cwd=ROOT, check=True)
        path = ROOT / "target" / "debug" / "phong"
    assert path.is_file(), f"{path}: the phong binary is missing"
    return path


def run_cli(cli: Path, *args: object, cwd: Path | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [str(cli), *map(str, args)], cwd=cwd, capture_output=True, text=True, check=False
    )


def decode_png(data: bytes) -> np.ndarray:
    """The pixels of a non-interlaced 8-bit RGB, 8-bit grey or 16-bit grey PNG (what phong
    writes): (H, W, 3) uint8, (H, W) uint8 or (H, W) uint16."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    at, idat, header = 8, b"", None
    while at < len(data):
        (length,) = struct.unpack(">I", data[at : at + 4])
        kind, body = data[at + 4 : at + 8], data[at + 8 : at + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        at += 12 + length
    assert header is not None, "no IHDR"
    width, height, depth, colour, _, _, interlace = header
    assert interlace == 0 and colour in (0, 2) and depth in (8, 16)
    channels = 3 if colour == 2 else 1
    bpp = channels * depth // 8
    stride = width * bpp
    raw = zlib.decompress(idat)
    rows = np.zeros((height, stride), dtype=np.uint8)
    previous = np.zeros(stride, dtype=np.int32)
    for y in range(height):
        start = y * (stride + 1)
        kind = raw[start]
        line = np.frombuffer(raw, dtype=np.uint8, count=stride, offset=start + 1).astype(np.int32)
        out = np.zeros(stride, dtype=np.int32)
        for x in range(stride):
            a = out[x - bpp] if x >= bpp else 0
            b = previous[x]
            c = previous[x - bpp] if x >= bpp else 0
            if kind == 0:
                predictor = 0
            elif kind == 1:
                predictor = a
            elif kind == 2:
                predictor = b
            elif kind == 3:
                predictor = (a + b) // 2
            else:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                predictor = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
            out[x] = (line[x] + predictor) & 0xFF
        rows[y] = out
        previous = out
    if depth == 16:
        return rows.view(">u2").astype(np.uint16).reshape(height, width)
    return rows.reshape(height, width, channels) if channels == 3 else rows
