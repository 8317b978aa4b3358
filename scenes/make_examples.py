#!/usr/bin/env python3
"""Writes the example scenes in this folder. Run it from anywhere: python3 scenes/make_examples.py

blender_room.glb  a scene laid out the way Blender's glTF exporter writes one: a node hierarchy
                  (an empty with children, quaternion rotations, non-uniform scale), one binary
                  .glb, 16-bit indices, an embedded PNG texture, KHR_materials_transmission /
                  _volume / _ior glass, a mirror, KHR_lights_punctual and a camera node.
unlit_panels.gltf a .gltf with an external .bin: three unlit panels of known colours in front of
                  a camera, for checks that need exact colours.
glass_cube.glb    the paper's Figure 9: a glass cube (n = 1.5, six portals) on a pedestal before
                  a striped backdrop on a checked floor; cameras "front" and "corner".
glass_cylinder.glb the paper's Figure 12: a 24-sided glass cylinder with flat faces (26 portals)
                  in the same surroundings; camera "front".
glass_prism.glb   a hexagonal glass prism (8 portals) in the same surroundings, with a standing
                  mirror beside it; cameras "front", "above" and "in_mirror" (the prism seen in
                  the mirror), for the accuracy report.
water_pool.glb    a tiled basin sunk into a paved floor, filled by a closed water box
                  (n = 1.333) with two boxes on its bottom; cameras "above", "grazing" and
                  "under_water" (the eye inside the water).
facing_mirrors.glb two parallel mirrors 3 m apart with a ball on a column between them; camera
                  "corridor" looks at one mirror slightly off its axis.
glass_slab.glb    a glass slab (1.2 m x 0.8 m x 0.1 m, n = 1.5) standing 1 m before a gridded
                  backdrop on a checked floor, for the accuracy report (bench/accuracy.py);
                  cameras "deg0", "deg30" and "deg60" look at its centre at those angles of
                  incidence.
layer_gallery.glb layer expressions (README "Layer expressions"): a stained-glass window (its
                  colour map times its refraction), a warm-tinted mirror under a dirt map, and a
                  panel whose expression needs five texture units; cameras "gallery", "panel"
                  and "window".
brushed_metal.glb a brushed-metal floor reflecting blurred by a roughness map (the alpha of its
                  texture), with a ball and two boxes on it; camera "floor".
rippled_pool.glb  water_pool.glb with layers: reflection and refraction looked up through a
                  scrolling ripple map and mixed by Fresnel, caustics moving over the tiles;
                  cameras "above" and "grazing".

The glass and water volumes keep 1 mm clear of everything else (SCENES.md: volumes do not nest
or touch, and coplanar faces would fight in the depth buffer).
"""
import json
import math
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))


def png_bytes(width, height, pixel, alpha=False):
    """An RGB PNG from pixel(x, y) -> (r, g, b) bytes (RGBA with `alpha`), with no library."""
    rows = b"".join(b"\x00" + b"".join(bytes(pixel(x, y)) for x in range(width))
                    for y in range(height))

    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data +
                struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))

    header = struct.pack(">IIBBBBB", width, height, 8, 6 if alpha else 2, 0, 0, 0)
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

    def mesh(self, name, shape, material, textured=True):
        positions, normals, uvs, indices = shape
        attributes = {"POSITION": self.floats(positions, 3, "VEC3", bounds=True),
                      "NORMAL": self.floats(normals, 3, "VEC3")}
        if textured:
            attributes["TEXCOORD_0"] = self.floats(uvs, 2, "VEC2")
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


def quad(corner, u, v, per_metre=1.0):
    """The parallelogram corner, corner + u, corner + u + v, corner + v, facing u × v, with
    texture coordinates in metres times per_metre so that textures keep their scale."""
    n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
    length = math.sqrt(sum(c * c for c in n))
    n = [c / length for c in n]
    lu = math.sqrt(sum(c * c for c in u)) * per_metre
    lv = math.sqrt(sum(c * c for c in v)) * per_metre
    positions = []
    for a, b in ((0, 0), (1, 0), (1, 1), (0, 1)):
        positions += [corner[i] + a * u[i] + b * v[i] for i in range(3)]
    # Row 0 of an image is at v = 0, so the far end of v gets v = 0 (walls stay upright).
    uvs = [0, lv, lu, lv, lu, 0, 0, 0]
    return positions, n * 4, uvs, [0, 1, 2, 0, 2, 3]


def merge(*shapes):
    positions, normals, uvs, indices = [], [], [], []
    for p, n, t, i in shapes:
        base = len(positions) // 3
        positions += p
        normals += n
        uvs += t
        indices += [base + k for k in i]
    return positions, normals, uvs, indices


def floor_rect(x0, x1, z0, z1, y=0.0, per_metre=1.0):
    """The rectangle x0..x1 by z0..z1 at height y, facing +Y."""
    return quad([x0, y, z1], [x1 - x0, 0, 0], [0, 0, z0 - z1], per_metre)


def cylinder(radius, height, sides):
    """A prism of `sides` flat faces about +Y, centred on the origin: every side and both caps
    have vertices of their own, so no normal is shared across an edge."""
    h = height / 2
    corners = [(radius * math.cos(2 * math.pi * k / sides),
                -radius * math.sin(2 * math.pi * k / sides)) for k in range(sides)]
    shapes = []
    for k in range(sides):
        (x0, z0), (x1, z1) = corners[k], corners[(k + 1) % sides]
        shapes.append(quad([x0, -h, z0], [x1 - x0, 0, z1 - z0], [0, height, 0]))
    for y, ny, order in ((h, 1, 1), (-h, -1, -1)):
        positions = [0, y, 0]
        uvs = [0.5, 0.5]
        for x, z in corners:
            positions += [x, y, z]
            uvs += [0.5 + x / (2 * radius), 0.5 + z / (2 * radius)]
        fan = []
        for k in range(sides):
            a, b = 1 + k, 1 + (k + 1) % sides
            fan += [0, a, b] if order > 0 else [0, b, a]
        shapes.append((positions, [0, ny, 0] * (sides + 1), uvs, fan))
    return merge(*shapes)


def stripes_png():
    """Eight coloured stripes crossed by a dark grid of square cells, so that a shift is visible
    in both directions."""
    palette = [(200, 60, 50), (230, 150, 40), (230, 210, 70), (90, 170, 80),
               (60, 140, 190), (70, 80, 170), (150, 80, 160), (220, 220, 215)]

    def pixel(x, y):
        if x % 16 == 0 or y % 16 == 0:
            return (40, 40, 45)
        return palette[x // 16]
    return png_bytes(128, 128, pixel)


def grid_png():
    """Square cells of four colours in a checker order, each crossed by a thin dark line, so
    that a shift or a bend shows anywhere on it."""
    palette = [(220, 215, 200), (200, 80, 60), (70, 140, 200), (230, 190, 60)]

    def pixel(x, y):
        if x % 16 < 2 or y % 16 < 2:
            return (35, 35, 40)
        return palette[(x // 16 + 2 * (y // 16)) % 4]
    return png_bytes(128, 128, pixel)


def checker_png(light, dark, cells=2, size=64):
    step = size // cells
    return png_bytes(size, size, lambda x, y: dark if (x // step + y // step) % 2 else light)


def tiles_png():
    """Four by four small pool tiles with white grout."""
    def pixel(x, y):
        if x % 16 < 2 or y % 16 < 2:
            return (235, 240, 240)
        return (40, 120, 170) if (x // 16 * 7 + y // 16 * 3) % 5 == 0 else (90, 170, 205)
    return png_bytes(64, 64, pixel)


class Stage(Gltf):
    """A lit scene of named nodes, all at the root: materials, lights and cameras by name."""

    def __init__(self):
        super().__init__("vitrum scenes/make_examples.py")
        self.doc["nodes"] = []
        self.lights = []

    def texture(self, name, png):
        self.add("images", {"bufferView": self.view(png), "mimeType": "image/png", "name": name})
        sampler = self.add("samplers", {"magFilter": 9729, "minFilter": 9987})
        return self.add("textures", {"sampler": sampler, "source": len(self.doc["images"]) - 1})

    def lit(self, name, colour, texture=None):
        pbr = {"baseColorFactor": list(colour) + [1], "metallicFactor": 0,
               "roughnessFactor": 0.8}
        if texture is not None:
            pbr["baseColorTexture"] = {"index": texture}
        return self.add("materials", {"name": name, "pbrMetallicRoughness": pbr})

    def glass(self, name, tint, ior, thickness):
        return self.add("materials", {"name": name, "pbrMetallicRoughness": {
            "baseColorFactor": list(tint) + [1], "metallicFactor": 0, "roughnessFactor": 0},
            "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1},
                           "KHR_materials_volume": {"thicknessFactor": thickness},
                           "KHR_materials_ior": {"ior": ior}}})

    def mirror(self, name):
        return self.add("materials", {"name": name, "pbrMetallicRoughness": {
            "baseColorFactor": [0.9, 0.9, 0.9, 1], "metallicFactor": 1, "roughnessFactor": 0}})

    def node(self, **fields):
        return self.add("nodes", fields)

    def layered(self, material, layers):
        """Gives a material a layer expression (README "Layer expressions")."""
        self.doc["materials"][material]["extras"] = {"vitrum": {"layers": layers}}
        return material

    def thing(self, name, shape, material, **fields):
        """A node of its own mesh, with texture coordinates only where its material has a
        texture or a layer expression (the validator reports unused ones)."""
        m = self.doc["materials"][material]
        textured = "baseColorTexture" in m["pbrMetallicRoughness"] or "extras" in m
        return self.node(name=name, mesh=self.mesh(name, shape, material, textured), **fields)

    def point_light(self, name, position, intensity, colour=(1, 1, 1)):
        self.lights.append({"name": name, "type": "point", "color": list(colour),
                            "intensity": intensity})
        self.node(name=name, translation=list(position),
                  extensions={"KHR_lights_punctual": {"light": len(self.lights) - 1}})

    def sun(self, name, direction, intensity, colour=(1, 1, 1)):
        self.lights.append({"name": name, "type": "directional", "color": list(colour),
                            "intensity": intensity})
        self.node(name=name, rotation=quat_look([0, 0, 0], direction),
                  extensions={"KHR_lights_punctual": {"light": len(self.lights) - 1}})

    def camera(self, name, eye, target, yfov_degrees=50):
        camera = self.add("cameras", {"name": name, "type": "perspective", "perspective": {
            "yfov": math.radians(yfov_degrees), "znear": 0.05, "zfar": 100}})
        self.node(name=name, camera=camera, translation=list(eye),
                  rotation=quat_look(eye, target))

    def write(self, file, background, ambient):
        used = ["KHR_lights_punctual"]
        if any("extensions" in m for m in self.doc["materials"]):
            used += ["KHR_materials_transmission", "KHR_materials_volume", "KHR_materials_ior"]
        self.doc["extensionsUsed"] = used
        self.doc["extensions"] = {"KHR_lights_punctual": {"lights": self.lights}}
        self.doc["scenes"] = [{"name": "Scene", "nodes": list(range(len(self.doc["nodes"]))),
                               "extras": {"vitrum": {"background": background,
                                                     "ambient": ambient}}}]
        self.doc["scene"] = 0
        with open(os.path.join(HERE, file), "wb") as f:
            f.write(self.glb())


def figure_set(g, half_width=4.0, depth=3.0):
    """The surroundings of the glass figures: a checked floor, a striped backdrop at
    z = -depth, a plain wall on the left and a stone pedestal 0.9 m tall at the origin; returns
    the pedestal's top."""
    floor = g.lit("Floor", (1, 1, 1), g.texture("checker", checker_png(
        (210, 205, 190), (70, 75, 90))))
    backdrop = g.lit("Backdrop", (1, 1, 1), g.texture("stripes", stripes_png()))
    stone = g.lit("Stone", (0.6, 0.58, 0.55))
    g.thing("Floor", floor_rect(-half_width, half_width, -depth, 4.0), floor)
    g.thing("Backdrop", quad([-half_width, 0, -depth], [2 * half_width, 0, 0], [0, 3, 0], 0.5),
            backdrop)
    g.thing("SideWall", quad([-half_width, 0, 4.0], [0, 0, -4.0 - depth], [0, 3, 0]),
            g.lit("Plaster", (0.8, 0.76, 0.68)))
    top = 0.9
    g.thing("Pedestal", box(0.7, top, 0.7), stone, translation=[0, top / 2, 0])
    # Something coloured behind and beside the glass, for refraction to move.
    g.thing("RedBall", sphere(0.3, 24, 12), g.lit("Red", (0.75, 0.1, 0.08)),
            translation=[-0.9, 0.3, -1.2])
    g.thing("GreenBox", box(0.5, 1.3, 0.5), g.lit("Green", (0.15, 0.55, 0.2)),
            translation=[0.8, 0.65, -1.6], rotation=quat_axis_angle((0, 1, 0), 30))
    g.point_light("Lamp", [1.5, 3.0, 2.5], 14, (1, 0.95, 0.88))
    g.sun("Sun", [-0.4, -1, -0.6], 0.5)
    return top


def glass_cube():
    g = Stage()
    top = figure_set(g)
    edge = 0.5
    glass = g.glass("Glass", (0.92, 0.97, 1.0), 1.5, edge)
    g.thing("GlassCube", box(edge, edge, edge), glass,
            translation=[0, top + 0.001 + edge / 2, 0])
    centre = [0, top + 0.001 + edge / 2, 0]
    g.camera("front", [0, centre[1], 2.6], centre, 40)
    g.camera("corner", [1.5, 2.1, 1.7], [0, centre[1] - 0.1, 0], 40)
    g.write("glass_cube.glb", [0.05, 0.06, 0.08], [0.15, 0.15, 0.15])


def glass_cylinder():
    g = Stage()
    top = figure_set(g)
    height = 0.7
    glass = g.glass("Glass", (0.92, 0.97, 1.0), 1.5, 0.6)
    centre = [0, top + 0.001 + height / 2, 0]
    g.thing("GlassCylinder", cylinder(0.3, height, 24), glass, translation=centre)
    g.camera("front", [0, centre[1] + 0.25, 2.4], [0, centre[1] - 0.1, 0], 40)
    g.write("glass_cylinder.glb", [0.05, 0.06, 0.08], [0.15, 0.15, 0.15])


def glass_prism():
    g = Stage()
    top = figure_set(g)
    height = 0.6
    glass = g.glass("Glass", (0.92, 0.97, 1.0), 1.5, 0.5)
    centre = [0, top + 0.001 + height / 2, 0]
    g.thing("GlassPrism", cylinder(0.28, height, 6), glass, translation=centre)
    # A standing mirror 1.5 m to the left of the prism, facing it.
    g.thing("Mirror", quad([-1.5, 0.7, 0.8], [0, 0, -1.6], [0, 1.3, 0]), g.mirror("Mirror"))
    g.camera("front", [0, centre[1] + 0.3, 2.2], [0, centre[1] - 0.05, 0], 40)
    g.camera("above", [0.2, centre[1] + 1.6, 0.9], [0, centre[1], 0], 40)
    # From beside the prism towards the mirror, which shows the prism from its far side.
    g.camera("in_mirror", [0.4, centre[1] + 0.3, 1.7], [-1.5, centre[1], 0.25], 40)
    g.write("glass_prism.glb", [0.05, 0.06, 0.08], [0.15, 0.15, 0.15])


def water_pool(layered=False):
    """The pool; `layered`: rippled_pool.glb, whose water's reflection and refraction are
    looked up through a scrolling ripple map and mixed by Fresnel, with caustics moving over
    the basin's tiles."""
    g = Stage()
    paving = g.lit("Paving", (1, 1, 1), g.texture("paving", checker_png(
        (200, 190, 170), (160, 150, 135), cells=4)))
    tiles = g.lit("Tiles", (1, 1, 1), g.texture("tiles", tiles_png()))
    wall = g.lit("Wall", (1, 1, 1), g.texture("stripes", stripes_png()))
    if layered:
        ripples = g.texture("ripples", ripples_png())
        caustics = g.texture("caustics", caustics_png())
        g.layered(tiles, "base * (lighting + 0.5 * texture(%d, 0.05, 0.03))" % caustics)
    # The basin: x in [-1.5, 1.5], z in [-1, 1], 1.2 m deep, sunk into a 7 m × 7 m floor.
    hx, hz, depth, size = 1.5, 1.0, 1.2, 4.5
    g.thing("Floor", merge(floor_rect(-size, size, hz, size),
                           floor_rect(-size, size, -size, -hz),
                           floor_rect(-size, -hx, -hz, hz),
                           floor_rect(hx, size, -hz, hz)), paving)
    # Inward-facing walls and bottom; the tiles are 12.5 cm.
    d = -depth
    g.thing("Basin", merge(floor_rect(-hx, hx, -hz, hz, d, 2),
                           quad([-hx, d, -hz], [2 * hx, 0, 0], [0, depth, 0], 2),
                           quad([hx, d, hz], [-2 * hx, 0, 0], [0, depth, 0], 2),
                           quad([-hx, d, hz], [0, 0, -2 * hz], [0, depth, 0], 2),
                           quad([hx, d, -hz], [0, 0, 2 * hz], [0, depth, 0], 2)), tiles)
    g.thing("BackWall", quad([-size, 0, -size], [2 * size, 0, 0], [0, 2.5, 0], 0.5), wall)
    # The water: 1 mm clear of the basin, its surface 10 cm below the rim.
    gap, surface = 0.001, -0.1
    water = g.glass("Water", (0.85, 0.95, 1.0), 1.333, depth)
    if layered:
        g.layered(water, "waves = texture(%d, 0.03, 0.02); "
                         "fresnel(offset(reflection, waves, 0.01), "
                         "factor * offset(refraction, waves, 0.02))" % ripples)
    g.thing("Water", box(2 * (hx - gap), surface - d - gap, 2 * (hz - gap)), water,
            translation=[0, (surface + d + gap) / 2, 0])
    # On the bottom, inside the water and clear of its faces.
    bottom = d + 2 * gap
    g.thing("RedBox", box(0.4, 0.4, 0.4), g.lit("Red", (0.8, 0.12, 0.08)),
            translation=[-0.6, bottom + 0.2, 0.25], rotation=quat_axis_angle((0, 1, 0), 20))
    g.thing("YellowBox", box(0.3, 0.6, 0.3), g.lit("Yellow", (0.9, 0.75, 0.1)),
            translation=[0.7, bottom + 0.3, -0.35], rotation=quat_axis_angle((0, 1, 0), -35))
    g.point_light("Lamp", [0.5, 3.0, 2.0], 14, (1, 0.95, 0.88))
    g.sun("Sun", [-0.3, -1, -0.5], 0.6)
    g.camera("above", [0.3, 3.0, 1.3], [0, d, 0], 50)
    g.camera("grazing", [0.3, 0.3, 1.8], [0, -0.25, -1.5], 45)
    if not layered:
        g.camera("under_water", [0.9, -0.9, 0.6], [-0.3, -0.1, -0.4], 70)
    g.write("rippled_pool.glb" if layered else "water_pool.glb", [0.45, 0.6, 0.8],
            [0.2, 0.2, 0.2])


def facing_mirrors():
    g = Stage()
    floor = g.lit("Floor", (1, 1, 1), g.texture("checker", checker_png(
        (210, 205, 190), (70, 75, 90), cells=4)))
    wall = g.lit("Wall", (1, 1, 1), g.texture("stripes", stripes_png()))
    plaster = g.lit("Plaster", (0.8, 0.76, 0.68))
    mirror = g.mirror("Mirror")
    # The room x in [-1.52, 1.52], z in [-3, 3]; the mirrors hang 2 cm off its long walls.
    hx, hz, height = 1.52, 3.0, 2.8
    g.thing("Floor", floor_rect(-hx, hx, -hz, hz), floor)
    g.thing("EndWalls", merge(quad([-hx, 0, -hz], [2 * hx, 0, 0], [0, height, 0], 0.5),
                              quad([hx, 0, hz], [-2 * hx, 0, 0], [0, height, 0], 0.5)), wall)
    g.thing("SideWalls", merge(quad([-hx, 0, hz], [0, 0, -2 * hz], [0, height, 0]),
                               quad([hx, 0, -hz], [0, 0, 2 * hz], [0, height, 0])), plaster)
    half = 1.5
    g.thing("MirrorWest", quad([-half, 0.4, 1.2], [0, 0, -2.4], [0, 1.8, 0]), mirror)
    g.thing("MirrorEast", quad([half, 0.4, -1.2], [0, 0, 2.4], [0, 1.8, 0]), mirror)
    g.thing("Column", box(0.25, 0.9, 0.25), plaster, translation=[0, 0.45, 0])
    g.thing("Ball", sphere(0.22, 32, 16), g.lit("Orange", (0.9, 0.4, 0.06)),
            translation=[0, 1.12, 0])
    g.point_light("Lamp", [0, 2.6, 0.3], 2.2, (1, 0.95, 0.88))
    g.sun("Sun", [0.3, -1, -0.4], 0.4)
    g.camera("corridor", [-0.9, 1.45, 0.6], [half, 1.25, -0.1], 55)
    g.write("facing_mirrors.glb", [0.05, 0.06, 0.08], [0.15, 0.15, 0.15])


def glass_slab():
    g = Stage()
    floor = g.lit("Floor", (1, 1, 1), g.texture("checker", checker_png(
        (210, 205, 190), (70, 75, 90))))
    backdrop = g.lit("Backdrop", (1, 1, 1), g.texture("grid", grid_png()))
    # The backdrop: 8 m x 3 m at z = -1, cells of 25 cm (8 to a texture repeat of 2 m).
    g.thing("Floor", floor_rect(-4.0, 4.0, -1.0, 4.0), floor)
    g.thing("Backdrop", quad([-4.0, 0, -1.0], [8.0, 0, 0], [0, 3, 0], 0.5), backdrop)
    # The slab stands on a stone plinth, 1 mm clear of it, its faces along x and y.
    width, height, thickness = 1.2, 0.8, 0.1
    plinth = 0.5
    g.thing("Plinth", box(0.4, plinth, 0.3), g.lit("Stone", (0.6, 0.58, 0.55)),
            translation=[0, plinth / 2, 0])
    centre = [0, plinth + 0.001 + height / 2, 0]
    g.thing("GlassSlab", box(width, height, thickness),
            g.glass("Glass", (0.92, 0.97, 1.0), 1.5, thickness), translation=centre)
    g.point_light("Lamp", [1.5, 3.0, 2.5], 14, (1, 0.95, 0.88))
    g.sun("Sun", [-0.4, -1, -0.6], 0.5)
    # Each camera 2.4 m from the slab's centre in its horizontal plane, at the angle of
    # incidence (from the slab's normal, +Z) its name gives.
    for degrees in (0, 30, 60):
        a = math.radians(degrees)
        g.camera("deg%d" % degrees,
                 [2.4 * math.sin(a), centre[1], 2.4 * math.cos(a)], centre, 40)
    g.write("glass_slab.glb", [0.05, 0.06, 0.08], [0.15, 0.15, 0.15])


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


def ripples_png(size=64):
    """A tileable normal map of crossing waves: red and green the normal's x and y (0.5 flat)."""
    def pixel(x, y):
        u, v = 2 * math.pi * x / size, 2 * math.pi * y / size
        dx = 0.5 * math.cos(2 * u + v) + 0.3 * math.cos(3 * u - 2 * v)
        dy = 0.5 * math.cos(2 * u + v) * 0.5 - 0.6 * math.cos(3 * u - 2 * v)
        return (int(127.5 + 90 * dx / 1.1), int(127.5 + 90 * dy / 1.1), 255)
    return png_bytes(size, size, pixel)


def caustics_png(size=64):
    """A tileable net of bright lines, as light focused by a rippled surface draws on a floor."""
    def pixel(x, y):
        u, v = 2 * math.pi * x / size, 2 * math.pi * y / size
        w = abs(math.sin(u + 0.6 * math.sin(v)) * math.sin(v + 0.6 * math.sin(2 * u)))
        c = int(255 * max(0.0, 1.0 - 4.0 * w) ** 2)
        return (c, c, c)
    return png_bytes(size, size, pixel)


def stained_glass_png():
    """Leaded panes of four colours, the lead dark and opaque."""
    palette = [(200, 40, 40), (40, 90, 200), (230, 190, 40), (50, 160, 80)]

    def pixel(x, y):
        if x % 32 < 3 or y % 32 < 3 or abs((x % 32) - (y % 32)) < 2:
            return (20, 20, 22)
        return palette[(x // 32 + (y // 32) * 3 + ((x % 32) > (y % 32))) % 4]
    return png_bytes(128, 128, pixel)


def dirt_png():
    """Dirt: a brownish grey whose alpha (its cover) grows from none in the top third to the
    bottom edge, in blotches."""
    def pixel(x, y):
        blotch = 0.5 + 0.25 * math.sin(x * 0.37) * math.cos(y * 0.23) + \
            0.25 * math.sin((x + 2 * y) * 0.11)
        cover = max(0.0, min(1.0, (max(0, y - 24) / 39.0) ** 2 * 1.6 * blotch))
        return (110, 95, 75, int(255 * cover))
    return png_bytes(64, 64, pixel, alpha=True)


def layer_gallery():
    """Three layered materials: a stained-glass window, a tinted mirror with a dirt map and a
    panel whose expression needs five texture units (split at --texture-units 2)."""
    g = Stage()
    floor = g.lit("Floor", (1, 1, 1), g.texture("checker", checker_png(
        (210, 205, 190), (70, 75, 90))))
    backdrop = g.lit("Backdrop", (1, 1, 1), g.texture("stripes", stripes_png()))
    g.thing("Floor", floor_rect(-4.0, 4.0, -3.0, 4.0), floor)
    g.thing("Backdrop", quad([-4.0, 0, -3.0], [8.0, 0, 0], [0, 3, 0], 0.5), backdrop)
    # Behind the cameras, for the mirror to show.
    g.thing("FrontWall", quad([4.0, 0, 4.0], [-8.0, 0, 0], [0, 3, 0], 0.5),
            g.lit("Grid", (1, 1, 1), g.texture("grid", grid_png())))
    g.thing("RedBall", sphere(0.3, 24, 12), g.lit("Red", (0.75, 0.1, 0.08)),
            translation=[-1.3, 0.3, -1.6])
    g.thing("GreenBox", box(0.5, 1.3, 0.5), g.lit("Green", (0.15, 0.55, 0.2)),
            translation=[-0.5, 0.65, -2.2], rotation=quat_axis_angle((0, 1, 0), 30))
    # The window: thin glass (no volume), its panes' colour multiplying what it lets through.
    window = g.add("materials", {"name": "StainedGlass", "pbrMetallicRoughness": {
        "baseColorFactor": [1, 1, 1, 1], "metallicFactor": 0, "roughnessFactor": 0,
        "baseColorTexture": {"index": g.texture("stained_glass", stained_glass_png())}},
        "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1}}})
    g.layered(window, "base * refraction")
    g.thing("Window", quad([-1.6, 0.2, -0.8], [1.4, 0, 0], [0, 1.4, 0]), window)
    # The mirror: tinted warm, dirt over it by the dirt map's alpha.
    mirror = g.add("materials", {"name": "DirtyMirror", "pbrMetallicRoughness": {
        "baseColorFactor": [1, 1, 1, 1], "metallicFactor": 1, "roughnessFactor": 0,
        "baseColorTexture": {"index": g.texture("dirt", dirt_png())}}})
    g.layered(mirror, "lerp(rgb(0.95, 0.85, 0.7) * reflection, base, alpha(base))")
    g.thing("Mirror", quad([0.4, 0.2, -1.2], [1.3, 0, 0.5], [0, 1.5, 0]), mirror)
    # The panel: a detail map and a light map over its base, and a glow through a mask; five
    # units in all: one pass at k = 8, three at k = 2.
    detail = g.texture("grid_detail", grid_png())
    light_map = g.texture("caustics", caustics_png())
    glow = g.texture("tiles", tiles_png())
    mask = g.texture("mask", checker_png((255, 255, 255), (0, 0, 0), cells=4))
    panel = g.lit("Panel", (1, 1, 1), g.texture("paving", checker_png(
        (200, 190, 170), (160, 150, 135), cells=4)))
    # The light map in glTF's occlusion slot, read by the expression's `occlusion`.
    g.doc["materials"][panel]["occlusionTexture"] = {"index": light_map}
    g.layered(panel, "base * texture(%d) * (lighting + 0.6 * occlusion) + "
                     "0.25 * texture(%d) * texture(%d)" % (detail, glow, mask))
    g.thing("Panel", quad([2.0, 0.2, -1.0], [1.2, 0, 0.6], [0, 1.2, 0]), panel)
    g.point_light("Lamp", [1.0, 3.0, 2.5], 14, (1, 0.95, 0.88))
    g.sun("Sun", [-0.4, -1, -0.6], 0.5)
    g.camera("gallery", [0.4, 1.3, 3.4], [0.4, 0.8, -1.0], 50)
    g.camera("panel", [2.6, 0.8, 0.6], [2.6, 0.8, -0.7], 50)
    g.camera("window", [-0.9, 0.9, 0.9], [-0.9, 0.9, -0.8], 55)
    g.write("layer_gallery.glb", [0.05, 0.06, 0.08], [0.15, 0.15, 0.15])


def brushed_png(size=128):
    """Brushed metal: fine grey streaks along u, its alpha the roughness (0.15 to 0.6), rougher
    in broad bands across the streaks."""
    def pixel(x, y):
        streak = 0.5 + 0.5 * math.sin(y * 1.7 + 3 * math.sin(y * 0.31))
        grey = int(170 + 40 * streak)
        rough = 0.15 + 0.45 * (0.5 + 0.5 * math.sin(2 * math.pi * x / size * 3))
        return (grey, grey, int(grey * 1.03), int(255 * rough))
    return png_bytes(size, size, pixel, alpha=True)


def brushed_metal():
    """A brushed-metal floor that reflects blurred by a roughness map (its texture's alpha),
    with coloured things standing on it."""
    g = Stage()
    metal = g.add("materials", {"name": "BrushedMetal", "pbrMetallicRoughness": {
        "baseColorFactor": [1, 1, 1, 1], "metallicFactor": 1, "roughnessFactor": 0,
        "baseColorTexture": {"index": g.texture("brushed", brushed_png())}}})
    g.layered(metal, "base * blur(reflection, alpha(base))")
    g.thing("Floor", floor_rect(-3.0, 3.0, -3.0, 3.0, 0.0, 0.5), metal)
    g.thing("Backdrop", quad([-3.0, 0, -3.0], [6.0, 0, 0], [0, 3, 0], 0.5),
            g.lit("Backdrop", (1, 1, 1), g.texture("stripes", stripes_png())))
    g.thing("RedBall", sphere(0.35, 32, 16), g.lit("Red", (0.75, 0.1, 0.08)),
            translation=[-0.7, 0.35, -0.5])
    g.thing("GreenBox", box(0.5, 1.2, 0.5), g.lit("Green", (0.15, 0.55, 0.2)),
            translation=[0.6, 0.6, -1.0], rotation=quat_axis_angle((0, 1, 0), 30))
    g.thing("YellowBox", box(0.4, 0.4, 0.4), g.lit("Yellow", (0.9, 0.75, 0.1)),
            translation=[0.2, 0.2, 0.6], rotation=quat_axis_angle((0, 1, 0), -20))
    g.point_light("Lamp", [1.0, 3.0, 2.0], 14, (1, 0.95, 0.88))
    g.sun("Sun", [-0.4, -1, -0.6], 0.5)
    g.camera("floor", [0.0, 1.1, 3.0], [0.0, 0.3, -0.8], 50)
    g.write("brushed_metal.glb", [0.05, 0.06, 0.08], [0.15, 0.15, 0.15])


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
    glass_cube()
    glass_cylinder()
    glass_prism()
    water_pool()
    facing_mirrors()
    glass_slab()
    layer_gallery()
    water_pool(layered=True)
    brushed_metal()
