"""A tiny PNG writer (zlib + struct), so that hearth needs no imaging library."""

from __future__ import annotations

import struct
import zlib
from pathlib import Path

import numpy as np
import numpy.typing as npt


def _chunk(kind: bytes, data: bytes) -> bytes:
    body = kind + data
    return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)


def encode_png(image: npt.ArrayLike) -> bytes:
    """Encodes an image as PNG bytes.

    Args:
        image: An ``HxWx3`` (RGB) or ``HxW`` (grey) array of ``uint8``.

    Returns:
        The bytes of an 8-bit PNG file.

    Raises:
        ValueError: If the array has another shape or dtype.
    """
    a = np.asarray(image)
    if a.dtype != np.uint8:
        raise ValueError(f"PNG images must be uint8, got {a.dtype}")
    if a.ndim == 2:
        color_type, channels = 0, 1
    elif a.ndim == 3 and a.shape[2] == 3:
        color_type, channels = 2, 3
    else:
        raise ValueError(f"PNG images must be HxW or HxWx3, got shape {a.shape}")
    h, w = a.shape[:2]
    if h == 0 or w == 0:
        raise ValueError(f"PNG images must not be empty, got shape {a.shape}")
    rows = np.ascontiguousarray(a).reshape(h, w * channels)
    # Filter type 0 (None) before every row.
    raw = np.concatenate([np.zeros((h, 1), dtype=np.uint8), rows], axis=1).tobytes()
    header = struct.pack(">IIBBBBB", w, h, 8, color_type, 0, 0, 0)
    return (
        b"\x89PNG\r\n\x1a\n"
        + _chunk(b"IHDR", header)
        + _chunk(b"IDAT", zlib.compress(raw, 6))
        + _chunk(b"IEND", b"")
    )


def write_png(path: str | Path, image: npt.ArrayLike) -> Path:
    """Writes an image to a PNG file, creating parent folders.

    Args:
        path: Where to write.
        image: An ``HxWx3`` or ``HxW`` ``uint8`` array.

    Returns:
        The path written.
    """
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    p.write_bytes(encode_png(image))
    return p


def read_png(path: str | Path) -> np.ndarray:
    """Reads back a PNG written by :func:`write_png` (8-bit, unfiltered or filtered).

    Args:
        path: The file.

    Returns:
        An ``HxWx3`` or ``HxW`` ``uint8`` array.
    """
    data = Path(path).read_bytes()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path} is not a PNG file")
    pos, idat, w, h, color_type = 8, b"", 0, 0, 0
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos : pos + 4])
        kind, body = data[pos + 4 : pos + 8], data[pos + 8 : pos + 8 + n]
        pos += 12 + n
        if kind == b"IHDR":
            w, h, depth, color_type = struct.unpack(">IIBB", body[:10])
            if depth != 8 or color_type not in (0, 2):
                raise ValueError("only 8-bit grey or RGB PNGs are supported")
        elif kind == b"IDAT":
            idat += body
    channels = 3 if color_type == 2 else 1
    stride = w * channels
    raw = zlib.decompress(idat)
    out = np.zeros((h, stride), dtype=np.uint8)
    prev = np.zeros(stride, dtype=np.int32)
    for y in range(h):
        f = raw[y * (stride + 1)]
        row = np.frombuffer(raw, np.uint8, stride, y * (stride + 1) + 1).astype(np.int32)
        if f == 0:
            cur = row
        elif f == 2:
            cur = (row + prev) & 0xFF
        else:
            raise ValueError(f"PNG filter type {f} is not supported by this reader")
        out[y] = cur
        prev = cur
    return out.reshape(h, w, 3) if channels == 3 else out
