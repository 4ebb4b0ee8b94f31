#!/usr/bin/env python3
"""Writes the seed corpus of the mesh_loader harness (tests/fuzz/corpus/mesh_loader): tiny
meshes in every format the project reads, each file "<format>\\n<file bytes>" (see
fuzz_mesh_loader.cpp). Some reference other files (OBJ mtllib, glTF buffer uris) on purpose,
among them the canary files the harness watches: a hardened loader must refuse them without
touching the file system.

    python3 tests/fuzz/make_mesh_seeds.py tests/fuzz/corpus/mesh_loader
"""
import base64
import json
import struct
import sys
from pathlib import Path

# A tetrahedron: 4 vertices, 4 outward triangles (0-based).
V = [(0.0, 0.0, 0.0), (0.05, 0.0, 0.0), (0.0, 0.05, 0.0), (0.0, 0.0, 0.05)]
F = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]


def normal(f):
    a, b, c = (V[i] for i in f)
    u = [b[k] - a[k] for k in range(3)]
    v = [c[k] - a[k] for k in range(3)]
    return (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])


def obj(extra_head="", faces=None):
    lines = [extra_head] if extra_head else []
    lines += [f"v {x} {y} {z}" for x, y, z in V]
    lines += ["f " + " ".join(str(i + 1) for i in f) for f in (faces or F)]
    return ("\n".join(lines) + "\n").encode()


def stl_ascii():
    out = ["solid tetra"]
    for f in F:
        out.append("  facet normal %g %g %g" % normal(f))
        out.append("    outer loop")
        out += ["      vertex %g %g %g" % V[i] for i in f]
        out += ["    endloop", "  endfacet"]
    out.append("endsolid tetra")
    return ("\n".join(out) + "\n").encode()


def stl_binary():
    data = b"binary tetra".ljust(80, b"\0") + struct.pack("<I", len(F))
    for f in F:
        data += struct.pack("<3f", *normal(f))
        for i in f:
            data += struct.pack("<3f", *V[i])
        data += b"\0\0"
    return data


def ply_header(fmt):
    return (f"ply\nformat {fmt} 1.0\nelement vertex {len(V)}\nproperty float x\n"
            f"property float y\nproperty float z\nelement face {len(F)}\n"
            "property list uchar int vertex_indices\nend_header\n").encode()


def ply_ascii():
    body = "".join(f"{x} {y} {z}\n" for x, y, z in V)
    body += "".join("3 %d %d %d\n" % f for f in F)
    return ply_header("ascii") + body.encode()


def ply_binary():
    body = b"".join(struct.pack("<3f", *v) for v in V)
    body += b"".join(struct.pack("<B3i", 3, *f) for f in F)
    return ply_header("binary_little_endian") + body


def off():
    body = f"OFF\n{len(V)} {len(F)} 0\n" + "".join(f"{x} {y} {z}\n" for x, y, z in V)
    body += "".join("3 %d %d %d\n" % f for f in F)
    return body.encode()


def gltf_buffer():
    positions = b"".join(struct.pack("<3f", *v) for v in V)
    indices = b"".join(struct.pack("<3H", *f) for f in F)
    return positions + indices, len(positions), len(indices)


def gltf_document(uri, length, positions_length, indices_length):
    return {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "scale": [1.0, 1.0, 1.0]}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "buffers": [{"byteLength": length} | ({"uri": uri} if uri is not None else {})],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": positions_length},
            {"buffer": 0, "byteOffset": positions_length, "byteLength": indices_length},
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": len(V), "type": "VEC3",
             "min": [0.0, 0.0, 0.0], "max": [0.05, 0.05, 0.05]},
            {"bufferView": 1, "componentType": 5123, "count": 3 * len(F), "type": "SCALAR"},
        ],
    }


def gltf(uri_kind):
    buffer, pl, il = gltf_buffer()
    if uri_kind == "data":
        uri = "data:application/octet-stream;base64," + base64.b64encode(buffer).decode()
    else:
        uri = uri_kind
    return json.dumps(gltf_document(uri, len(buffer), pl, il), separators=(",", ":")).encode()


def glb():
    buffer, pl, il = gltf_buffer()
    text = json.dumps(gltf_document(None, len(buffer), pl, il), separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    buffer += b"\0" * (-len(buffer) % 4)
    body = struct.pack("<I4s", len(text), b"JSON") + text + struct.pack("<I4s", len(buffer), b"BIN\0") + buffer
    return struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body


def dae():
    positions = " ".join(f"{c}" for v in V for c in v)
    indices = " ".join(str(i) for f in F for i in f)
    return f"""<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
<library_geometries><geometry id="g"><mesh>
<source id="p"><float_array id="pa" count="{3 * len(V)}">{positions}</float_array>
<technique_common><accessor source="#pa" count="{len(V)}" stride="3"><param name="X" type="float"/>
<param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>
<vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
<triangles count="{len(F)}"><input semantic="VERTEX" source="#v" offset="0"/><p>{indices}</p></triangles>
</mesh></geometry></library_geometries>
<library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
<scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
""".encode()


SEEDS = {
    "obj_tetra": ("obj", obj()),
    "obj_quads_normals": ("obj", b"o quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\n"
                                 b"vn 0 0 1\nvt 0 0\nf 1/1/1 2/1/1 3/1/1 4/1/1\nf -5 -4 -1\n"
                                 b"g side\nf 2 3 5\nf 3 4 5\nf 4 1 5\n"),
    "obj_mtllib_external": ("obj", obj("mtllib tetra.mtl\nusemtl skin")),
    "stl_ascii": ("stl", stl_ascii()),
    "stl_binary": ("stl", stl_binary()),
    "ply_ascii": ("ply", ply_ascii()),
    "ply_binary": ("ply", ply_binary()),
    "off_tetra": ("off", off()),
    "gltf_data_uri": ("gltf", gltf("data")),
    "gltf_external_uri": ("gltf", gltf("tetra.bin")),
    # The harness plants tetra.bin canaries in the working directory and in
    # /tmp/frogger-fuzz-canary (file_canary.hpp) and aborts when a loader opens one.
    "gltf_absolute_uri": ("gltf", gltf("/tmp/frogger-fuzz-canary/tetra.bin")),
    "gltf_file_uri": ("gltf", gltf("file:///tmp/frogger-fuzz-canary/tetra.bin")),
    "gltf_parent_uri": ("gltf", gltf("../frogger-fuzz-canary/tetra.bin")),
    "gltf_missing_uri": ("gltf", gltf("/nonexistent/frogger-fuzz/tetra.bin")),
    "glb_tetra": ("glb", glb()),
    "dae_tetra": ("dae", dae()),
}


def main():
    out = Path(sys.argv[1])
    out.mkdir(parents=True, exist_ok=True)
    for name, (fmt, data) in SEEDS.items():
        (out / name).write_bytes(fmt.encode() + b"\n" + data)


if __name__ == "__main__":
    main()
