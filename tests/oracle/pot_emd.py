#!/usr/bin/env python3
"""Oracle for tests/test_emd.cpp: the exact EMD of each problem by POT's network simplex (ot.lp.emd_c).

Usage: pot_emd.py PROBLEMS OUT

PROBLEMS (little-endian): uint32 count, then per problem uint32 n, uint32 m, float64 a[n], float64 b[m],
float64 cost[n*m] (row-major). OUT receives count float64 distances, NaN where POT did not report an
optimal solution. Exit status 3 means numpy or POT is not installed (the test skips).
"""
import struct
import sys

try:
    import numpy as np
    import ot
except ImportError as error:  # the C++ test turns this into GTEST_SKIP
    print(f"pot_emd.py: {error}", file=sys.stderr)
    sys.exit(3)


def read_problems(data):
    (count,) = struct.unpack_from("<I", data, 0)
    offset = 4
    for _ in range(count):
        n, m = struct.unpack_from("<II", data, offset)
        offset += 8
        a = np.frombuffer(data, "<f8", n, offset).copy()
        offset += 8 * n
        b = np.frombuffer(data, "<f8", m, offset).copy()
        offset += 8 * m
        cost = np.frombuffer(data, "<f8", n * m, offset).reshape(n, m).copy()
        offset += 8 * n * m
        yield a, b, cost
    if offset != len(data):
        raise ValueError(f"{len(data) - offset} trailing bytes in the problem file")


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    with open(sys.argv[1], "rb") as f:
        data = f.read()
    distances = []
    for a, b, cost in read_problems(data):
        _, distance, _, _, status = ot.lp.emd_c(a, b, cost, 100000000, 1)
        distances.append(distance if status == 1 else float("nan"))
    with open(sys.argv[2], "wb") as f:
        f.write(np.asarray(distances, dtype="<f8").tobytes())
    return 0


if __name__ == "__main__":
    sys.exit(main())
