#!/usr/bin/env python3
"""Writes the example scenes in this folder. Run it from anywhere: python3 scenes/make_examples.py

blender_room.glb  a scene laid out the way Blender's glTF exporter writes one: a node hierarchy
                  (an empty with children, quaternion rotations, non-uniform scale), one binary
                  .glb, 16-bit indices, an embedded PNG texture, KHR_materials_transmission /
                  _volume / _ior glass, a mirror, KHR_lights_punctual and a camera node.
unlit_panels.gltf a .gltf with an external .bin: three unlit panels of known colours in front of
                  a camera, for checks that need exact colours.
"""
import json
import math
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))


def png_bytes(width, height, pixel):
    """An RGB PNG from pixel(x, y) -> (r, g, b) bytes, with no library."""
    rows = b"".join(b"\x00" + b"".join(bytes(pixel(x, y)) for x in range(width))
                    for y in range(height))

    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data +
                struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))

    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) +
            chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b""))


def quat_axis_angle(axis, degrees):
    x, y, z = axis
    n = math.sqrt(x * x + y * y + z * z)
    s = math.sin(math.radians(degrees) / 2) / n
    return [x * s, y * s, z * s, math.cos(math.radians(degrees) / 2)]


def quat_look(eye, target):
    """The rotation that turns -Z towards target with +Y up (a camera or light node)."""
    f = [t - e for t, e in zip(target, eye)]
    n = math.sqrt(sum(c * c for c in f))
    f = [c / n for c in f]
    z = [-c for c in f]
    up = [0.0, 1.0, 0.0]
    x = [up[1] * z[2] - up[2] * z[1], up[2] * z[0] - up[0] * z[2], up[0] * z[1] - up[1] * z[0]]
    n = math.sqrt(sum(c * c for c in x))
    x = [c / n for c in x]
    y = [z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0]]
    m00, m11, m22 = x[0], y[1], z[2]
    trace = m00 + m11 + m22
    if trace > 0:
        s = 0.5 / math.sqrt(trace + 1.0)
        return [(y[2] - z[1]) * s, (z[0] - x[2]) * s, (x[1] - y[0]) * s, 0.25 / s]
    if m00 > m11 and m00 > m22:
        s = 2.0 * math.sqrt(1.0 + m00 - m11 - m22)
        return [0.25 * s, (y[0] + x[1]) / s, (z[0] + x[2]) / s, (y[2] - z[1]) / s]
    if m11 > m22:
        s = 2.0 * math.sqrt(1.0 + m11 - m00 - m22)
        return [(y[0] + x[1]) / s, 0.25 * s, (z[1] + y[2]) / s, (z[0] - x[2]) / s]
    s = 2.0 * math.sqrt(1.0 + m22 - m00 - m11)
    return [(z[0] + x[2]) / s, (z[1] + y[2]) / s, 0.25 * s, (x[1] - y[0]) / s]


class Gltf:
    def __init__(self, generator):
        self.doc = {"asset": {"generator": generator, "version": "2.0"}}
        self.bin = bytearray()

    def add(self, key, item):
        self.doc.setdefault(key, []).append(item)
        return len(self.doc[key]) - 1

    def view(self, data, target=None):
        while len(self.bin) % 4:
            self.bin.append(0)
        view = {"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data)}
        if target:
            view["target"] = target
        self.bin += data
        return self.add("bufferViews", view)

    def floats(self, values, width, kind, bounds=False):
        data = struct.pack("<%df" % len(values), *values)
        accessor = {"bufferView": self.view(data, 34962), "componentType": 5126,
                    "count": len(values) // width, "type": kind}
        if bounds:
            accessor["min"] = [min(values[i::width]) for i in range(width)]
            accessor["max"] = [max(values[i::width]) for i in range(width)]
        return self.add("accessors", accessor)

    def indices(self, values):
        data = struct.pack("<%dH" % len(values), *values)
        return self.add("accessors", {"bufferView": self.view(data, 34963),
                                      "componentType": 5123, "count": len(values),
                                      "type": "SCALAR"})

    def mesh(self, name, shape, material):
        positions, normals, uvs, indices = shape
        attributes = {"POSITION": self.floats(positions, 3, "VEC3", bounds=True),
                      "NORMAL": self.floats(normals, 3, "VEC3"),
                      "TEXCOORD_0": self.floats(uvs, 2, "VEC2")}
        return self.add("meshes", {"name": name, "primitives": [
            {"attributes": attributes, "indices": self.indices(indices),
             "material": material}]})

    def glb(self):
        self.doc["buffers"] = [{"byteLength": len(self.bin)}]
        text = json.dumps(self.doc, separators=(",", ":")).encode()
        text += b" " * (-len(text) % 4)
        binary = bytes(self.bin) + b"\x00" * (-len(self.bin) % 4)
        total = 12 + 8 + len(text) + 8 + len(binary)
        return (struct.pack("<III", 0x46546C67, 2, total) +
                struct.pack("<II", len(text), 0x4E4F534A) + text +
                struct.pack("<II", len(binary), 0x004E4942) + binary)


def box(sx, sy, sz):
    """A box centred on the origin, 24 vertices with flat normals."""
    hx, hy, hz = sx / 2, sy / 2, sz / 2
    faces = [((1, 0, 0), (0, 0, -1), (0, 1, 0)), ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
             ((0, 1, 0), (1, 0, 0), (0, 0, -1)), ((0, -1, 0), (1, 0, 0), (0, 0, 1)),
             ((0, 0, 1), (1, 0, 0), (0, 1, 0)), ((0, 0, -1), (-1, 0, 0), (0, 1, 0))]
    positions, normals, uvs, indices = [], [], [], []
    for n, u, v in faces:
        base = len(positions) // 3
        for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
            p = [n[i] * (hx, hy, hz)[i] + a * u[i] * (hx, hy, hz)[i] + b * v[i] * (hx, hy, hz)[i]
                 for i in range(3)]
            positions += p
            normals += n
            uvs += [(a + 1) / 2, (1 - b) / 2]
        indices += [base, base + 1, base + 2, base, base + 2, base + 3]
    return positions, normals, uvs, indices


def plane(sx, sz, repeat=1.0):
    """Blender's plane: the XZ square facing +Y."""
    hx, hz = sx / 2, sz / 2
    positions = [-hx, 0, hz, hx, 0, hz, hx, 0, -hz, -hx, 0, -hz]
    uvs = [0, repeat, repeat, repeat, repeat, 0, 0, 0]
    return positions, [0, 1, 0] * 4, uvs, [0, 1, 2, 0, 2, 3]


def sphere(radius, slices, stacks):
    positions, normals, uvs, indices = [], [], [], []
    for j in range(stacks + 1):
        theta = math.pi * j / stacks
        for i in range(slices + 1):
            phi = 2 * math.pi * i / slices
            n = (math.sin(theta) * math.cos(phi), math.cos(theta), -math.sin(theta) * math.sin(phi))
            positions += [radius * c for c in n]
            normals += n
            uvs += [i / slices, j / stacks]
    row = slices + 1
    for j in range(stacks):
        for i in range(slices):
            a, b = j * row + i, (j + 1) * row + i
            if j:
                indices += [a, b, a + 1]
            if j != stacks - 1:
                indices += [a + 1, b, b + 1]
    return positions, normals, uvs, indices


def blender_room():
    g = Gltf("Khronos glTF Blender I/O v3.6.27")
    g.doc["extensionsUsed"] = ["KHR_materials_transmission", "KHR_materials_volume",
                               "KHR_materials_ior", "KHR_lights_punctual"]
    checker = png_bytes(64, 64, lambda x, y: (200, 200, 190) if (x // 8 + y // 8) % 2
                        else (60, 70, 90))
    g.add("images", {"bufferView": g.view(checker), "mimeType": "image/png", "name": "checker"})
    g.add("samplers", {"magFilter": 9729, "minFilter": 9987})
    g.add("textures", {"sampler": 0, "source": 0})
    floor = g.add("materials", {"name": "Floor", "pbrMetallicRoughness": {
        "baseColorTexture": {"index": 0}, "metallicFactor": 0, "roughnessFactor": 0.5}})
    wall = g.add("materials", {"name": "Wall", "doubleSided": True, "pbrMetallicRoughness": {
        "baseColorFactor": [0.8, 0.75, 0.6, 1], "metallicFactor": 0, "roughnessFactor": 0.5}})
    wood = g.add("materials", {"name": "Wood", "pbrMetallicRoughness": {
        "baseColorFactor": [0.45, 0.25, 0.1, 1], "metallicFactor": 0, "roughnessFactor": 0.6}})
    red = g.add("materials", {"name": "Red", "pbrMetallicRoughness": {
        "baseColorFactor": [0.8, 0.1, 0.1, 1], "metallicFactor": 0, "roughnessFactor": 0.4}})
    glass = g.add("materials", {"name": "Glass", "pbrMetallicRoughness": {
        "baseColorFactor": [0.95, 0.98, 1.0, 1], "metallicFactor": 0, "roughnessFactor": 0},
        "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1},
                       "KHR_materials_volume": {"thicknessFactor": 0.08},
                       "KHR_materials_ior": {"ior": 1.45}}})
    mirror = g.add("materials", {"name": "Mirror", "pbrMetallicRoughness": {
        "baseColorFactor": [0.9, 0.9, 0.9, 1], "metallicFactor": 1, "roughnessFactor": 0}})

    meshes = {
        "Floor": g.mesh("Plane", plane(6, 6, 3), floor),
        "Wall": g.mesh("Plane.001", plane(6, 3), wall),
        "SideWall": g.mesh("Plane.003", plane(3, 6), wall),
        "Top": g.mesh("Cube", box(2, 2, 2), wood),
        "Leg": g.mesh("Cube.001", box(2, 2, 2), wood),
        "Slab": g.mesh("Cube.002", box(1, 1, 1), glass),
        "Ball": g.mesh("Sphere", sphere(1, 24, 12), red),
        "Mirror": g.mesh("Plane.002", plane(1, 1), mirror),
    }
    nodes = []

    def node(**fields):
        nodes.append(fields)
        return len(nodes) - 1

    legs = [node(name="Leg.%03d" % i, mesh=meshes["Leg"], translation=[x, -0.38, z],
                 scale=[0.05, 0.36, 0.05])
            for i, (x, z) in enumerate([(-0.9, -0.4), (0.9, -0.4), (-0.9, 0.4), (0.9, 0.4)])]
    top = node(name="TableTop", mesh=meshes["Top"], scale=[1.0, 0.03, 0.5])
    slab = node(name="GlassSlab", mesh=meshes["Slab"], translation=[0.1, 0.33, 0.0],
                rotation=quat_axis_angle((0, 1, 0), 25), scale=[0.8, 0.6, 0.08])
    ball = node(name="Sphere", mesh=meshes["Ball"], translation=[0.6, 0.21, 0.2],
                scale=[0.18, 0.18, 0.18])
    table = node(name="Table", translation=[0, 0.75, 0], rotation=quat_axis_angle((0, 1, 0), -10),
                 children=legs + [top, slab, ball])
    floor_node = node(name="Floor", mesh=meshes["Floor"])
    back = node(name="BackWall", mesh=meshes["Wall"], translation=[0, 1.5, -3],
                rotation=quat_axis_angle((1, 0, 0), 90))
    side = node(name="SideWall", mesh=meshes["SideWall"], translation=[-3, 1.5, 0],
                rotation=quat_axis_angle((0, 0, 1), -90))
    mirror_node = node(name="Mirror", mesh=meshes["Mirror"], translation=[-2.98, 1.4, 0.4],
                       rotation=quat_axis_angle((0, 0, 1), -90), scale=[1.1, 1, 1.6])
    g.doc["extensions"] = {"KHR_lights_punctual": {"lights": [
        {"name": "Light", "type": "point", "color": [1, 0.92, 0.8], "intensity": 12},
        {"name": "Sun", "type": "directional", "color": [1, 1, 1], "intensity": 0.6}]}}
    lamp = node(name="Light", translation=[1.2, 2.6, 1.5],
                extensions={"KHR_lights_punctual": {"light": 0}})
    sun = node(name="Sun", rotation=quat_look([0, 0, 0], [-0.3, -1, -0.5]),
               extensions={"KHR_lights_punctual": {"light": 1}})
    g.add("cameras", {"name": "Camera", "type": "perspective", "perspective": {
        "aspectRatio": 1.7777777, "yfov": 0.6911112, "zfar": 100, "znear": 0.1}})
    eye = [2.6, 1.9, 3.4]
    camera = node(name="Camera", camera=0, translation=eye, rotation=quat_look(eye, [-0.3, 0.9, 0]))
    g.doc["nodes"] = nodes
    g.doc["scenes"] = [{"name": "Scene", "nodes": [table, floor_node, back, side, mirror_node,
                                                    lamp, sun, camera],
                        "extras": {"vitrum": {"background": [0.05, 0.06, 0.08],
                                              "ambient": [0.15, 0.15, 0.15]}}}]
    g.doc["scene"] = 0
    with open(os.path.join(HERE, "blender_room.glb"), "wb") as f:
        f.write(g.glb())


def unlit_panels():
    g = Gltf("vitrum scenes/make_examples.py")
    g.doc["extensionsUsed"] = ["KHR_materials_unlit"]
    colours = [[1, 0, 0, 1], [0, 1, 0, 1], [0.2158605, 0.2158605, 0.2158605, 1]]
    for i, colour in enumerate(colours):
        g.add("materials", {"name": "Panel%d" % i, "extensions": {"KHR_materials_unlit": {}},
                            "pbrMetallicRoughness": {"baseColorFactor": colour}})
    positions = [-0.5, -0.5, 0, 0.5, -0.5, 0, 0.5, 0.5, 0, -0.5, 0.5, 0]
    shape = (positions, [0, 0, 1] * 4, [0, 1, 1, 1, 1, 0, 0, 0], [0, 1, 2, 0, 2, 3])
    nodes = [{"name": "Panel%d" % i, "mesh": g.mesh("Panel%d" % i, shape, i),
              "translation": [(i - 1) * 1.2, 0, -3]} for i in range(3)]
    g.add("cameras", {"type": "perspective", "perspective": {"yfov": 0.9, "znear": 0.1}})
    nodes.append({"name": "Front", "camera": 0})
    g.doc["nodes"] = nodes
    g.doc["scenes"] = [{"nodes": [0, 1, 2, 3]}]
    g.doc["scene"] = 0
    g.doc["extras"] = {"vitrum": {"background": [0, 0, 0.05]}}
    g.doc["buffers"] = [{"byteLength": len(g.bin), "uri": "unlit_panels.bin"}]
    with open(os.path.join(HERE, "unlit_panels.bin"), "wb") as f:
        f.write(g.bin)
    with open(os.path.join(HERE, "unlit_panels.gltf"), "w") as f:
        json.dump(g.doc, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    blender_room()
    unlit_panels()
