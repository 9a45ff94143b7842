"""Minimal reader of the .vtu files mps writes (appended raw binary, UInt64 headers).

Used by the plotting scripts; the tests read the same files with VTK's own reader.
"""
import re
import struct

import numpy as np

_TYPES = {"Float64": "<f8", "Float32": "<f4", "Int32": "<i4", "Int64": "<i8", "UInt8": "u1"}


def read_vtu(path):
    """Returns a dict: 'points' (N x 3) and every point-data array by name."""
    raw = open(path, "rb").read()
    start = raw.index(b'<AppendedData encoding="raw">')
    base = raw.index(b"_", start) + 1
    header = raw[:start].decode()
    arrays = {}
    for match in re.finditer(r'<DataArray type="(\w+)" Name="(\w+)" NumberOfComponents="(\d+)" '
                             r'format="appended" offset="(\d+)"/>', header):
        dtype, name, components, offset = match.groups()
        offset = base + int(offset)
        (nbytes,) = struct.unpack_from("<Q", raw, offset)
        values = np.frombuffer(raw, dtype=_TYPES[dtype], count=nbytes // np.dtype(_TYPES[dtype]).itemsize,
                               offset=offset + 8)
        components = int(components)
        arrays[name] = values.reshape(-1, components) if components > 1 else values
    arrays["points"] = arrays.pop("position")
    return arrays


def read_pvd(path):
    """Returns [(time, file)] of a .pvd collection, files relative to the .pvd's folder."""
    text = open(path).read()
    return [(float(t), f) for t, f in re.findall(r'timestep="([^"]+)" part="0" file="([^"]+)"', text)]
