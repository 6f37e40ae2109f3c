#!/usr/bin/env python3
"""Oracle for tests/test_hungarian.cpp: the optimal cost of each rectangular assignment problem
by scipy.optimize.linear_sum_assignment.

Usage: linear_sum_assignment.py PROBLEMS OUT

PROBLEMS (little-endian): uint32 count, then per problem uint32 rows, uint32 cols, float64
cost[rows*cols] (row-major). OUT receives count float64 minimal costs. Exit status 3 means numpy
or scipy is not installed (the test skips).
"""
import struct
import sys

try:
    import numpy as np
    from scipy.optimize import linear_sum_assignment
except ImportError as error:  # the C++ test turns this into GTEST_SKIP
    print(f"linear_sum_assignment.py: {error}", file=sys.stderr)
    sys.exit(3)


def main():
    data = open(sys.argv[1], "rb").read()
    (count,) = struct.unpack_from("<I", data, 0)
    offset = 4
    out = []
    for _ in range(count):
        rows, cols = struct.unpack_from("<II", data, offset)
        offset += 8
        cost = np.frombuffer(data, "<f8", rows * cols, offset).reshape(rows, cols)
        offset += 8 * rows * cols
        r, c = linear_sum_assignment(cost)
        out.append(float(cost[r, c].sum()))
    with open(sys.argv[2], "wb") as f:
        f.write(struct.pack("<%dd" % len(out), *out))


if __name__ == "__main__":
    main()
