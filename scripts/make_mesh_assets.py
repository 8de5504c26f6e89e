#!/usr/bin/env python3
"""Writes the glTF assets VVRT ships (assets/meshes/): the headset scene's plinth and floor, and a
controller model. Made here, not downloaded, so they can be regenerated and reviewed; the output
is committed (scripts/make_mesh_assets.py && git diff assets/meshes; a test checks that the
committed files are what the script writes). Units: metres, Y up, as
glTF. The app loads them through the same path as `--mesh` (raycast/src/mesh_asset.cpp).

    plinth.glb      a 0.6 x 0.9 x 0.6 m stand whose top (y = 0.9) is where a volume sits,
                    with a 2 cm bevelled top edge; flat faces (no NORMAL: face normals)
    floor.glb       a 6 x 6 m floor at y = 0, checkered 0.5 m tiles from a 16x16 texture (8 texels a tile)
                    (repeat-wrapped uvs), facing up
    controller.glb  a hand controller: a 12 cm grip (cylinder, smooth normals) tilted 30 degrees
                    forward, topped by a tracking ring (torus); its aim ray leaves along -Z from
                    the origin, as the OpenXR aim pose's
"""
import json
import math
import os
import struct
import zlib

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "assets", "meshes")


def png(w, h, rgba):
    raw = b"".join(b"\0" + bytes(rgba[y * w * 4:(y + 1) * w * 4]) for y in range(h))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


class Glb:
    def __init__(self):
        self.buf = bytearray()
        self.views, self.accessors, self.meshes, self.materials = [], [], [], []
        self.images, self.textures, self.samplers, self.nodes = [], [], [], []

    def _view(self, data, target=None):
        while len(self.buf) % 4:
            self.buf.append(0)
        view = {"buffer": 0, "byteOffset": len(self.buf), "byteLength": len(data)}
        if target:
            view["target"] = target
        self.buf.extend(data)
        self.views.append(view)
        return len(self.views) - 1

    def _accessor(self, values, n, kind, ctype=5126, target=34962):
        fmt = {5126: "f", 5125: "I"}[ctype]
        flat = [c for v in values for c in (v if isinstance(v, tuple) else (v,))]
        a = {"bufferView": self._view(struct.pack("<%d%s" % (len(flat), fmt), *flat), target),
             "componentType": ctype, "count": len(values), "type": kind}
        if kind == "VEC3" and ctype == 5126:
            a["min"] = [min(v[i] for v in values) for i in range(3)]
            a["max"] = [max(v[i] for v in values) for i in range(3)]
        self.accessors.append(a)
        return len(self.accessors) - 1

    def material(self, colour, texture=None):
        pbr = {"baseColorFactor": list(colour) + [1.0], "metallicFactor": 0.0, "roughnessFactor": 0.9}
        if texture is not None:
            pbr["baseColorTexture"] = {"index": texture}
        self.materials.append({"pbrMetallicRoughness": pbr})
        return len(self.materials) - 1

    def texture(self, w, h, rgba):
        self.images.append({"bufferView": self._view(png(w, h, rgba)), "mimeType": "image/png"})
        self.samplers.append({"magFilter": 9729, "minFilter": 9729, "wrapS": 10497, "wrapT": 10497})
        self.textures.append({"source": len(self.images) - 1, "sampler": len(self.samplers) - 1})
        return len(self.textures) - 1

    def primitive(self, positions, indices, material, normals=None, uvs=None):
        attributes = {"POSITION": self._accessor(positions, len(positions), "VEC3")}
        if normals:
            attributes["NORMAL"] = self._accessor(normals, len(normals), "VEC3")
        if uvs:
            attributes["TEXCOORD_0"] = self._accessor(uvs, len(uvs), "VEC2")
        return {"attributes": attributes, "indices": self._accessor(indices, len(indices), "SCALAR", 5125, 34963),
                "material": material}

    def mesh(self, primitives, name):
        self.meshes.append({"name": name, "primitives": primitives})
        return len(self.meshes) - 1

    def node(self, **fields):
        self.nodes.append(fields)
        return len(self.nodes) - 1

    def write(self, path, roots):
        j = {"asset": {"version": "2.0", "generator": "vvrt scripts/make_mesh_assets.py"},
             "scene": 0, "scenes": [{"nodes": roots}], "nodes": self.nodes, "meshes": self.meshes,
             "materials": self.materials, "accessors": self.accessors, "bufferViews": self.views}
        if self.images:
            j.update(images=self.images, textures=self.textures, samplers=self.samplers)
        while len(self.buf) % 4:
            self.buf.append(0)
        j["buffers"] = [{"byteLength": len(self.buf)}]
        text = json.dumps(j, separators=(",", ":")).encode()
        text += b" " * (-len(text) % 4)
        body = struct.pack("<I", len(text)) + b"JSON" + text + struct.pack("<I", len(self.buf)) + b"BIN\0" + self.buf
        with open(path, "wb") as f:
            f.write(struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body)


def r(v):  # 6 decimals: the files are reproducible to the byte
    return tuple(round(c, 6) for c in v)


def plinth(path):
    g = Glb()
    w, h, b = 0.3, 0.9, 0.02  # half width, height, bevel
    # The outline of a bevelled box: the body's corners, then the top ring inset by the bevel.
    ring = lambda hw, y: [(-hw, y, -hw), (hw, y, -hw), (hw, y, hw), (-hw, y, hw)]
    pos = ring(w, 0.0) + ring(w, h - b) + ring(w - b, h)
    idx = []
    for lo, hi in ((0, 4), (4, 8)):  # the sides, then the bevel
        for i in range(4):
            a, c = lo + i, lo + (i + 1) % 4
            idx += [a, c, hi + (i + 1) % 4, a, hi + (i + 1) % 4, hi + i]
    idx += [8, 11, 10, 8, 10, 9]  # top, facing up
    idx += [0, 1, 2, 0, 2, 3]  # bottom, facing down
    g.mesh([g.primitive([r(p) for p in pos], idx, g.material((0.55, 0.56, 0.6)))], "plinth")
    g.node(mesh=0, name="plinth")
    g.write(path, [0])


def floor(path):
    g = Glb()
    half, tiles = 3.0, 12
    pos = [(-half, 0.0, -half), (half, 0.0, -half), (half, 0.0, half), (-half, 0.0, half)]
    uv = [(0.0, 0.0), (tiles / 2, 0.0), (tiles / 2, tiles / 2), (0.0, tiles / 2)]  # 2 tiles per texture repeat
    light, dark = [200, 200, 196, 255], [150, 152, 158, 255]
    # 8 texels a tile: the mesh pass filters bilinearly (RENDERING.md §10), which blurs a 2x2
    # texture into soft blotches; at 8 texels only each tile's edge is blended.
    side = 16
    rgba = []
    for y in range(side):
        for x in range(side):
            rgba += light if (x < side // 2) == (y < side // 2) else dark
    tex = g.texture(side, side, rgba)
    prim = g.primitive(pos, [0, 2, 1, 0, 3, 2], g.material((1.0, 1.0, 1.0), tex), normals=[(0.0, 1.0, 0.0)] * 4,
                       uvs=uv)
    g.mesh([prim], "floor")
    g.node(mesh=0, name="floor")
    g.write(path, [0])


def controller(path):
    g = Glb()
    segments = 24
    # The grip: a capped cylinder of radius 1.8 cm from y = -0.12 to 0, smooth sides.
    pos, nrm, idx = [], [], []
    rad, y0, y1 = 0.018, -0.12, 0.0
    for i in range(segments + 1):
        a = 2 * math.pi * i / segments
        n = (math.cos(a), 0.0, math.sin(a))
        pos += [r((rad * n[0], y0, rad * n[2])), r((rad * n[0], y1, rad * n[2]))]
        nrm += [r(n), r(n)]
    for i in range(segments):
        a = 2 * i
        idx += [a, a + 1, a + 3, a, a + 3, a + 2]
    for y, ny in ((y0, -1.0), (y1, 1.0)):  # caps
        centre = len(pos)
        pos.append((0.0, y, 0.0))
        nrm.append((0.0, ny, 0.0))
        for i in range(segments):
            a = 2 * math.pi * i / segments
            pos.append(r((rad * math.cos(a), y, rad * math.sin(a))))
            nrm.append((0.0, ny, 0.0))
        for i in range(segments):
            p, q = centre + 1 + i, centre + 1 + (i + 1) % segments
            idx += [centre, q, p] if ny > 0 else [centre, p, q]
    grip = g.primitive(pos, idx, g.material((0.18, 0.18, 0.2)), normals=nrm)
    # The tracking ring: a torus of radius 4 cm (tube 0.6 cm) around the aim axis, above the grip.
    pos, nrm, idx = [], [], []
    big, small, tube = 0.04, 0.006, 12
    for i in range(segments + 1):
        u = 2 * math.pi * i / segments
        for k in range(tube + 1):
            v = 2 * math.pi * k / tube
            n = (math.cos(u) * math.cos(v), math.sin(u) * math.cos(v), math.sin(v))
            c = (big * math.cos(u), big * math.sin(u), 0.0)
            pos.append(r((c[0] + small * n[0], c[1] + small * n[1], c[2] + small * n[2])))
            nrm.append(r(n))
    row = tube + 1
    for i in range(segments):
        for k in range(tube):
            a, b = i * row + k, (i + 1) * row + k
            idx += [a, b, b + 1, a, b + 1, a + 1]
    ring = g.primitive(pos, idx, g.material((0.85, 0.45, 0.12)), normals=nrm)
    g.mesh([grip], "grip")
    g.mesh([ring], "ring")
    tilt = math.radians(30.0)  # the grip leans back from the aim ray, as held
    g.node(name="controller", children=[1, 2])
    g.node(mesh=0, name="grip", translation=[0.0, -0.01, 0.03],
           rotation=[round(math.sin(tilt / 2), 6), 0.0, 0.0, round(math.cos(tilt / 2), 6)])
    g.node(mesh=1, name="ring", translation=[0.0, 0.0, 0.0])
    g.write(path, [0])


if __name__ == "__main__":
    import sys
    OUT = sys.argv[1] if len(sys.argv) > 1 else OUT  # another folder: to compare with the committed files
    os.makedirs(OUT, exist_ok=True)
    plinth(os.path.join(OUT, "plinth.glb"))
    floor(os.path.join(OUT, "floor.glb"))
    controller(os.path.join(OUT, "controller.glb"))
    for name in ("plinth.glb", "floor.glb", "controller.glb"):
        print("wrote", os.path.normpath(os.path.join(OUT, name)), os.path.getsize(os.path.join(OUT, name)), "bytes")
