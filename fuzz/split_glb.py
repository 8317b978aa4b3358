#!/usr/bin/env python3
"""Splits a .glb into a .gltf and its binary buffer, the buffer named by --bin: how the
fuzzers' .gltf seeds (fuzz/seeds) and the folder they read from (fuzz/folder) were made.

    fuzz/split_glb.py scenes/glass_slab.glb fuzz/seeds/glass_slab.gltf --bin fuzz/folder/glass_slab.bin
"""
import argparse
import json
import pathlib
import struct


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("glb", type=pathlib.Path)
    parser.add_argument("gltf", type=pathlib.Path)
    parser.add_argument("--bin", type=pathlib.Path, required=True)
    args = parser.parse_args()

    data = args.glb.read_bytes()
    magic, version, length = struct.unpack_from("<4sII", data, 0)
    if magic != b"glTF" or version != 2 or length != len(data):
        raise SystemExit(f"{args.glb}: not a whole GLB 2.0 file")
    json_length, json_type = struct.unpack_from("<II", data, 12)
    document = json.loads(data[20:20 + json_length])
    bin_start = 20 + json_length
    bin_length, bin_type = struct.unpack_from("<II", data, bin_start)
    if json_type != 0x4E4F534A or bin_type != 0x004E4942:
        raise SystemExit(f"{args.glb}: expected a JSON chunk then a BIN chunk")
    args.bin.write_bytes(data[bin_start + 8:bin_start + 8 + bin_length])
    document["buffers"][0]["uri"] = args.bin.name
    args.gltf.write_text(json.dumps(document, separators=(",", ":")) + "\n")


if __name__ == "__main__":
    main()
