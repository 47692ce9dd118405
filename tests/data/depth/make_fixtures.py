#!/usr/bin/python3
"""Writes the small depth-file fixtures of tests/learned/test_depth_io.cc (generated, no licence
concerns): foreign byte orders and dtypes that our own writers never produce.
  depth_be.pfm      3 x 2 'Pf', big endian (scale +1), rows stored bottom to top
  depth_f8_be.npy   2 x 3 '>f8' (NPY 1.0)
  depth_u2.npy      2 x 3 x 1 '<u2'
Values: row r, column c -> 1 + r + 0.25 * c (NaN at row 0, column 2 in the float files)."""
import math
import struct

def value(r, c):
    return float("nan") if (r, c) == (0, 2) else 1 + r + 0.25 * c

def npy(path, descr, shape, data):
    header = "{'descr': '%s', 'fortran_order': False, 'shape': %s, }" % (descr, shape)
    header += " " * ((64 - (10 + len(header) + 1) % 64) % 64) + "\n"
    with open(path, "wb") as f:
        f.write(b"\x93NUMPY\x01\x00" + struct.pack("<H", len(header)) + header.encode() + data)

with open("depth_be.pfm", "wb") as f:
    f.write(b"Pf\n3 2\n1.0\n")
    for r in (1, 0):  # bottom row first
        f.write(b"".join(struct.pack(">f", value(r, c)) for c in range(3)))
npy("depth_f8_be.npy", ">f8", "(2, 3)",
    b"".join(struct.pack(">d", value(r, c)) for r in range(2) for c in range(3)))
npy("depth_u2.npy", "<u2", "(2, 3, 1)",
    b"".join(struct.pack("<H", 100 * r + c) for r in range(2) for c in range(3)))
