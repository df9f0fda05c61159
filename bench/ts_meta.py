"""Reads the "meta" section of a binary T' (docs/ts-format.md, "The binary T'"), or a whole
ts.json, into a dict: options, figures, plan, kernels, task. Standard library only."""
import json
import struct

MAGIC = b"MARS-TS\x1a"
HEADER = struct.Struct("<8sIIQIIQQQQ")  # 64 bytes
SECTION = struct.Struct("<16sIIQQQ")    # 48 bytes


def read_meta(path):
    with open(path, "rb") as f:
        head = f.read(HEADER.size)
        if not head.startswith(MAGIC):
            f.seek(0)
            return json.load(f)
        (_, version, _, file_bytes, sections, words, states, transitions, _, _) = HEADER.unpack(head)
        table = f.read(SECTION.size * sections)
        for k in range(sections):
            name, elem, _, offset, count, _ = SECTION.unpack_from(table, SECTION.size * k)
            if name.rstrip(b"\0") == b"meta":
                f.seek(offset)
                meta = json.loads(f.read(count * elem))
                meta["binary"] = {"version": version, "file_bytes": file_bytes,
                                  "words_per_state": words, "states": states,
                                  "transitions": transitions}
                return meta
    raise ValueError(f"{path}: no meta section")
