#!/usr/bin/env python3
"""Writes the seed corpus of fuzz_gltf (tests/data/corpus/gltf/): small glTF 2.0 files, valid and
hostile, each a few hundred bytes. Run from the repository root; the output is committed."""
import base64, json, os, struct, subprocess, zlib

OUT = "tests/data/corpus/gltf"


def png(w, h, rgba):
    raw = b"".join(b"\0" + bytes(rgba[y * w * 4:(y + 1) * w * 4]) for y in range(h))
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def jpeg(w, h, colour):
    """A baseline JPEG of one flat colour, from ImageMagick (scripts/setup.sh installs it)."""
    return subprocess.run(["convert", "-size", "%dx%d" % (w, h), "xc:rgb(%d,%d,%d)" % colour,
                           "-strip", "-quality", "90", "jpeg:-"], check=True, capture_output=True).stdout


def model(positions, indices=None, normals=None, uvs=None, image=None, mode=4, index_type=5125, nodes=None,
          mime="image/png"):
    buf = bytearray()
    views, accessors = [], []
    def add(data, count, ctype, typ):
        while len(buf) % 4:
            buf.append(0)
        views.append({"buffer": 0, "byteOffset": len(buf), "byteLength": len(data)})
        buf.extend(data)
        accessors.append({"bufferView": len(views) - 1, "componentType": ctype, "count": count, "type": typ})
        return len(accessors) - 1
    flat = [c for p in positions for c in p]
    attributes = {"POSITION": add(struct.pack("<%df" % len(flat), *flat), len(positions), 5126, "VEC3")}
    accessors[-1]["min"] = [min(p[i] for p in positions) for i in range(3)]
    accessors[-1]["max"] = [max(p[i] for p in positions) for i in range(3)]
    if normals:
        flat = [c for n in normals for c in n]
        attributes["NORMAL"] = add(struct.pack("<%df" % len(flat), *flat), len(normals), 5126, "VEC3")
    if uvs:
        flat = [c for t in uvs for c in t]
        attributes["TEXCOORD_0"] = add(struct.pack("<%df" % len(flat), *flat), len(uvs), 5126, "VEC2")
    prim = {"attributes": attributes, "mode": mode, "material": 0}
    if indices is not None:
        fmt = {5121: "B", 5123: "H", 5125: "I"}[index_type]
        prim["indices"] = add(struct.pack("<%d%s" % (len(indices), fmt), *indices), len(indices), index_type, "SCALAR")
    pbr = {"baseColorFactor": [0.8, 0.5, 0.3, 1.0]}
    j = {"asset": {"version": "2.0"}, "meshes": [{"primitives": [prim]}],
         "materials": [{"pbrMetallicRoughness": pbr}]}
    if image is not None:
        while len(buf) % 4:
            buf.append(0)
        views.append({"buffer": 0, "byteOffset": len(buf), "byteLength": len(image)})
        buf.extend(image)
        j["images"] = [{"bufferView": len(views) - 1, "mimeType": mime}]
        j["samplers"] = [{"wrapS": 33071, "wrapT": 33648}]
        j["textures"] = [{"source": 0, "sampler": 0}]
        pbr["baseColorTexture"] = {"index": 0}
    while len(buf) % 4:
        buf.append(0)
    j["nodes"] = nodes or [{"mesh": 0}]
    j["scenes"] = [{"nodes": [0]}]
    j["scene"] = 0
    j["bufferViews"] = views
    j["accessors"] = accessors
    j["buffers"] = [{"byteLength": len(buf)}]
    return j, bytes(buf)


def gltf(name, j, buf):
    j = json.loads(json.dumps(j))
    j["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(buf).decode()
    with open(os.path.join(OUT, name), "w") as f:
        json.dump(j, f, separators=(",", ":"))


def glb(name, j, buf):
    text = json.dumps(j, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    body = struct.pack("<I", len(text)) + b"JSON" + text + struct.pack("<I", len(buf)) + b"BIN\0" + buf
    with open(os.path.join(OUT, name), "wb") as f:
        f.write(struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body)


os.makedirs(OUT, exist_ok=True)
tri = [(0, 0, 0), (1, 0, 0), (0, 1, 0)]
j, b = model(tri, [0, 1, 2], normals=[(0, 0, 1)] * 3)
gltf("seed_triangle.gltf", j, b)
glb("seed_triangle.glb", j, b)
quad = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0)]
j, b = model(quad, [0, 1, 2, 3], uvs=[(0, 0), (1, 0), (0, 1), (1, 1)], mode=5, index_type=5123,
             image=png(2, 2, [255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 128]))
glb("seed_textured_strip.glb", j, b)
j, b = model(quad, [0, 1, 2, 3], uvs=[(0, 0), (1, 0), (0, 1), (1, 1)], mode=5, index_type=5123,
             image=jpeg(4, 4, (200, 60, 30)), mime="image/jpeg")
glb("seed_textured_jpeg.glb", j, b)
j, b = model(quad, [0, 1, 2, 3], mode=6, index_type=5121,
             nodes=[{"children": [1], "translation": [1, 2, 3], "scale": [2, 2, 2]},
                    {"mesh": 0, "rotation": [0, 0.7071, 0, 0.7071], "children": [2]},
                    {"mesh": 0, "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, -1, 1]}])
gltf("seed_hierarchy_fan.gltf", j, b)
j, b = model(tri, [0, 1, 7])
gltf("index_past_vertices.gltf", j, b)
j, b = model(tri, [0, 1, 2], nodes=[{"mesh": 0, "children": [0]}])
gltf("node_cycle.gltf", j, b)
j, b = model(tri, [0, 1, 2])
j["accessors"][0]["count"] = 1 << 30
gltf("accessor_count_huge.gltf", j, b)
j, b = model(tri, None, nodes=[{"mesh": 0, "scale": [0, 0, 0]}])
gltf("zero_scale.gltf", j, b)
