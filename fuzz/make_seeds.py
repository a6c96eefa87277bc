#!/usr/bin/env python3
"""Writes the small fuzz seeds (a few hundred bytes each) into fuzz/seeds/<target>/.

Small seeds keep every execution cheap (the 32-49 KB teapot seeds held the OBJ target near
330 exec/s). The JPEG seeds (a 16 x 8 gradient: baseline,
progressive, grey) are made here too, with Pillow when it is installed (`pip install pillow`);
without it the checked-in ones are kept.
"""
import base64, json, os, struct, zlib

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "seeds")

def put(target, name, data):
    os.makedirs(os.path.join(ROOT, target), exist_ok=True)
    with open(os.path.join(ROOT, target, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())

def png(w, h, color_type, depth, rows, plte=None, trns=None):
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))
    raw = b"".join(b"\0" + r for r in rows)
    out = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, depth, color_type, 0, 0, 0))
    if plte: out += chunk(b"PLTE", plte)
    if trns: out += chunk(b"tRNS", trns)
    return out + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")

rgb = png(2, 2, 2, 8, [bytes([255, 0, 0, 0, 255, 0]), bytes([0, 0, 255, 255, 255, 255])])
put("texture", "rgb2x2.png", rgb)
put("texture", "gray_alpha16.png", png(2, 1, 4, 16, [bytes(range(8))]))
put("texture", "palette1.png", png(3, 2, 3, 1, [b"\xa0", b"\x40"], plte=b"\x00\x00\x00\xff\xff\xff", trns=b"\x80"))
put("texture", "rgba3x1.png", png(3, 1, 6, 8, [bytes(range(12))]))
try:
    from PIL import Image
    gradient = Image.new("RGB", (16, 8))
    for y in range(8):
        for x in range(16):
            gradient.putpixel((x, y), (x * 16, y * 32, 128))
    os.makedirs(os.path.join(ROOT, "texture"), exist_ok=True)
    gradient.save(os.path.join(ROOT, "texture", "gradient16x8.jpg"), quality=90)
    gradient.save(os.path.join(ROOT, "texture", "gradient16x8_progressive.jpg"), quality=75, progressive=True)
    gradient.convert("L").save(os.path.join(ROOT, "texture", "gray16x8.jpg"), quality=80)
except ImportError:
    pass

V = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
put("obj", "cube.obj",
    "# cube\nmtllib cube.mtl\no cube\n" + V +
    "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 -1\nvn 0 0 1\nvn 1 0 0\n"
    "usemtl red\ns 1\nf 1/1/1 4/4/1 3/3/1 2/2/1\nf 5/1/2 6/2/2 7/3/2 8/4/2\n"
    "g side\nusemtl blue\nf 2/1/3 3/2/3 7/3/3 6/4/3\nf -8/-4/-3 -7/-3/-3 -3/-2/-3\n"
    "l 1 2\np 3\nusemtl red\nf 1//1 2//1 6//1\nf 4 8 7\n")
put("obj", "colors.obj", "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nv 0 0 1 1 1 1\nf 1 2 3 4\n")

put("mtl", "two.mtl",
    "# two materials\nnewmtl red\nKa 0.1 0.1 0.1\nKd 0.9 0.1 0.1 # inline\nKs 0.5 0.5 0.5\n"
    "Ns 10\nillum 2\nNi 1.5\nd 1\nTr 0\nmap_Kd -s 1 1 1 -o 0.5 -bm 0.3 -clamp on tex.png\n\n"
    "newmtl plain\nKd 0.5\nillum 1\nKs 1\nmap_Bump b.png\nbump c.png\nKe 0 0 0\n")

# PLY: a tetrahedron, ascii and binary little endian, with normals.
tet_v = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
tet_f = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
head = ("ply\nformat {}\ncomment tet\nelement vertex 4\nproperty float x\nproperty float y\n"
        "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
        "element face 4\nproperty list uchar int vertex_indices\nend_header\n")
put("ply", "tet_ascii.ply", head.format("ascii 1.0") +
    "".join(f"{x} {y} {z} 0 0 1\n" for x, y, z in tet_v) + "".join(f"3 {a} {b} {c}\n" for a, b, c in tet_f))
body = b"".join(struct.pack("<6f", x, y, z, 0, 0, 1) for x, y, z in tet_v)
body += b"".join(struct.pack("<B3i", 3, *f) for f in tet_f)
put("ply", "tet_binary.ply", head.format("binary_little_endian 1.0").encode() + body)
bhead = head.replace("property float", "property double").replace("uchar int", "uchar uint")
body = b"".join(struct.pack(">6d", x, y, z, 0, 0, 1) for x, y, z in tet_v)
body += b"".join(struct.pack(">B3I", 3, *f) for f in tet_f)
put("ply", "tet_be_double.ply", bhead.format("binary_big_endian 1.0").encode() + body)

# STL: the tetrahedron, ascii and binary.
txt = "solid tet\n"
for f in tet_f:
    txt += " facet normal 0 0 1\n  outer loop\n" + "".join(
        "   vertex {} {} {}\n".format(*tet_v[i]) for i in f) + "  endloop\n endfacet\n"
put("stl", "tet_ascii.stl", txt + "endsolid tet\n")
b = b"binary tet".ljust(80, b" ") + struct.pack("<I", len(tet_f))
for f in tet_f:
    b += struct.pack("<3f", 0, 0, 1) + b"".join(struct.pack("<3f", *tet_v[i]) for i in f) + b"\0\0"
put("stl", "tet_binary.stl", b)

# glTF: one quad with normals, uvs, a material with an embedded PNG texture; and a GLB.
pos = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]
buf = b"".join(struct.pack("<3f", *p) for p in pos)                # 0..48 positions
buf += b"".join(struct.pack("<3f", 0, 0, 1) for _ in pos)          # 48..96 normals
buf += b"".join(struct.pack("<2f", p[0], p[1]) for p in pos)       # 96..128 uvs
buf += struct.pack("<6H", 0, 1, 2, 0, 2, 3)                       # 128..140 indices
def doc(buffer, image):
    return {
        "asset": {"version": "2.0"}, "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "translation": [0, 0, 1], "children": [1]}, {"mesh": 0, "scale": [1, -1, 1]}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2},
                                    "indices": 3, "material": 0}]}],
        "materials": [{"name": "m", "pbrMetallicRoughness": {"baseColorFactor": [1, 0.5, 0.5, 1],
                                                             "baseColorTexture": {"index": 0}}}],
        "textures": [{"source": 0, "sampler": 0}],
        "samplers": [{"wrapS": 33071, "wrapT": 33648}],
        "images": [image],
        "buffers": [buffer],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 128},
                        {"buffer": 0, "byteOffset": 128, "byteLength": 12}],
        "accessors": [
            {"bufferView": 0, "byteOffset": 0, "componentType": 5126, "count": 4, "type": "VEC3",
             "min": [0, 0, 0], "max": [1, 1, 0]},
            {"bufferView": 0, "byteOffset": 48, "componentType": 5126, "count": 4, "type": "VEC3"},
            {"bufferView": 0, "byteOffset": 96, "componentType": 5126, "count": 4, "type": "VEC2"},
            {"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"}],
    }
uri = "data:application/octet-stream;base64," + base64.b64encode(buf).decode()
img = {"uri": "data:image/png;base64," + base64.b64encode(rgb).decode()}
put("gltf", "quad.gltf.bin", b"\0" + json.dumps(doc({"byteLength": len(buf), "uri": uri}, img), separators=(",", ":")).encode())
blob = buf + rgb
blob += b"\0" * (-len(blob) % 4)
d = doc({"byteLength": len(blob)}, {"bufferView": 2, "mimeType": "image/png"})
d["bufferViews"].append({"buffer": 0, "byteOffset": len(buf), "byteLength": len(rgb)})
js = json.dumps(d, separators=(",", ":")).encode()
js += b" " * (-len(js) % 4)
glb = b"glTF" + struct.pack("<II", 2, 12 + 8 + len(js) + 8 + len(blob))
glb += struct.pack("<I", len(js)) + b"JSON" + js + struct.pack("<I", len(blob)) + b"BIN\0" + blob
put("gltf", "quad.glb.bin", b"\1" + glb)
