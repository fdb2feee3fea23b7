#!/usr/bin/env python3
"""Writes fuzz_hid seeds: each real descriptor given, in the target's input
format (u16 little-endian length, descriptor, then reports as a length byte
and the bytes), followed by reports for every input Report ID it declares.

    hid_seeds.py OUT_DIR DESCRIPTOR.rdesc...
"""

import os
import random
import struct
import sys


def input_report_ids(descriptor):
    """Report IDs in force at each Input item, walking the short items."""
    ids, current, i = set(), 0, 0
    while i < len(descriptor):
        prefix = descriptor[i]
        if prefix == 0xFE:  # long item: size byte, tag byte, data
            i += 3 + (descriptor[i + 1] if i + 1 < len(descriptor) else 0)
            continue
        size = (0, 1, 2, 4)[prefix & 3]
        data = int.from_bytes(descriptor[i + 1:i + 1 + size], "little")
        if prefix & 0xFC == 0x84:  # global Report ID
            current = data
        elif prefix & 0xFC == 0x80:  # main Input
            ids.add(current)
        i += 1 + size
    return sorted(ids)


def main():
    out_dir, paths = sys.argv[1], sys.argv[2:]
    rng = random.Random(1)
    for path in paths:
        descriptor = open(path, "rb").read()
        reports = b""
        for report_id in input_report_ids(descriptor):
            payload = bytes(rng.randrange(256) for _ in range(rng.randrange(8, 40)))
            report = (bytes([report_id]) if report_id else b"") + payload
            reports += bytes([len(report)]) + report
        name = os.path.splitext(os.path.basename(path))[0] + ".hid"
        with open(os.path.join(out_dir, name), "wb") as f:
            f.write(struct.pack("<H", len(descriptor)) + descriptor + reports)


if __name__ == "__main__":
    main()
