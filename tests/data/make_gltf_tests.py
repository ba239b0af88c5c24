#!/usr/bin/env python3
"""Writes the glTF test inputs in models/ and bad/ (no dependencies).

models/lights.gltf  ground quad, a camera and three KHR_lights_punctual lights
models/lamp.gltf    ground quad and a point light, no camera (gets framed)
models/split.gltf   one triangle whose buffer is an external, percent-encoded
                    file ("split data.bin")
models/two_sided.gltf  a doubleSided ground seen and lit from below
bad/*.gltf, *.glb   broken files, each of which must fail with a clean error
"""
import base64, json, math, os, random, struct

HERE = os.path.dirname(os.path.abspath(__file__))


def pack(fmt, values):
    return struct.pack("<" + fmt * len(values), *values)


def ground(size=4.0):
    h = size / 2
    positions = [-h, 0, h, h, 0, h, h, 0, -h, -h, 0, -h]
    normals = [0, 1, 0] * 4
    indices = [0, 1, 2, 0, 2, 3]
    blob = pack("f", positions) + pack("f", normals) + pack("H", indices)
    views = [
        {"buffer": 0, "byteOffset": 0, "byteLength": 48},
        {"buffer": 0, "byteOffset": 48, "byteLength": 48},
        {"buffer": 0, "byteOffset": 96, "byteLength": 12},
    ]
    accessors = [
        {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-h, 0, -h], "max": [h, 0, h]},
        {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
        {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"},
    ]
    return blob, views, accessors


def data_uri(blob):
    return "data:application/octet-stream;base64," + base64.b64encode(blob).decode()


def quat_from_to(a, b):
    """Shortest-arc rotation taking unit vector a to unit vector b, as x, y, z, w."""
    cross = [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    w = 1 + sum(a[k] * b[k] for k in range(3))
    q = cross + [w]
    n = math.sqrt(sum(x * x for x in q))
    return [x / n for x in q]


def document(lights=None, camera=True):
    blob, views, accessors = ground()
    nodes = [{"name": "ground", "mesh": 0}]
    doc = {
        "asset": {"version": "2.0", "generator": "Umbra make_gltf_tests.py"},
        "scene": 0,
        "scenes": [{"nodes": []}],
        "nodes": nodes,
        "meshes": [{"name": "ground", "primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2, "material": 0}]}],
        "materials": [{"name": "grass", "pbrMetallicRoughness": {"baseColorFactor": [0.3, 0.6, 0.2, 1], "metallicFactor": 0, "roughnessFactor": 1}}],
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [{"byteLength": len(blob), "uri": data_uri(blob)}],
    }
    if camera:
        angle = -math.atan2(2, 6)
        doc["cameras"] = [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1, "zfar": 50}}]
        nodes.append({"name": "camera", "camera": 0, "translation": [0, 2, 6],
                      "rotation": [math.sin(angle / 2), 0, 0, math.cos(angle / 2)]})
    if lights:
        doc["extensionsUsed"] = ["KHR_lights_punctual"]
        doc["extensions"] = {"KHR_lights_punctual": {"lights": [l for l, _ in lights]}}
        for index, (light, node) in enumerate(lights):
            node = dict(node)
            node["extensions"] = {"KHR_lights_punctual": {"light": index}}
            nodes.append(node)
    doc["scenes"][0]["nodes"] = list(range(len(nodes)))
    return doc


def write(path, doc):
    with open(os.path.join(HERE, path), "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")


def main():
    s = math.sqrt(0.5)
    torch_dir = [-s, -s, 0]
    lights = [
        ({"type": "directional", "name": "sun", "color": [1, 0.9, 0.8], "intensity": 2},
         {"name": "sun", "rotation": [-s, 0, 0, s]}),
        ({"type": "point", "name": "bulb", "intensity": 100},
         {"name": "bulb", "translation": [0, 4, 0]}),
        ({"type": "spot", "name": "torch", "intensity": 50, "range": 20,
          "spot": {"innerConeAngle": 0, "outerConeAngle": math.pi / 4}},
         {"name": "torch", "translation": [3, 3, 0], "rotation": quat_from_to([0, 0, -1], torch_dir)}),
    ]
    write("models/lights.gltf", document(lights))
    write("models/lamp.gltf", document(lights[1:2], camera=False))

    # A double-sided ground seen from below and lit by a lamp under it: drawn
    # (a one-sided ground would be culled) and lit from its underside.
    two = document([({"type": "point", "name": "under", "intensity": 20},
                     {"name": "under", "translation": [0.8, -1.5, 0.5]})])
    two["materials"][0]["doubleSided"] = True
    angle = math.atan2(2, 6)
    camera = next(n for n in two["nodes"] if n.get("name") == "camera")
    camera["translation"] = [0, -2, 6]
    camera["rotation"] = [math.sin(angle / 2), 0, 0, math.cos(angle / 2)]
    write("models/two_sided.gltf", two)

    # One triangle with an external buffer whose name needs percent-encoding.
    tri = pack("f", [0, 0, 0, 1, 0, 0, 0, 1, 0])
    with open(os.path.join(HERE, "models/split data.bin"), "wb") as f:
        f.write(tri)
    split = {
        "asset": {"version": "2.0"},
        "scenes": [{"nodes": [0]}],
        "nodes": [{"name": "triangle", "mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}],
        "bufferViews": [{"buffer": 0, "byteLength": 36}],
        "buffers": [{"byteLength": 36, "uri": "split%20data.bin"}],
    }
    write("models/split.gltf", split)

    # --- broken files ---
    bad = json.loads(json.dumps(split))
    bad["buffers"][0]["uri"] = data_uri(tri)
    bad["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 7
    write("bad/accessor_out_of_range.gltf", bad)

    bad = json.loads(json.dumps(split))
    bad["buffers"][0]["uri"] = data_uri(tri)
    bad["accessors"][0]["count"] = 1000000000
    write("bad/huge_count.gltf", bad)

    bad = json.loads(json.dumps(split))
    bad["buffers"][0]["uri"] = "buf.bin"
    write("bad/missing_buffer.gltf", bad)

    bad = json.loads(json.dumps(split))
    bad["buffers"][0]["uri"] = "../models/split%20data.bin"
    write("bad/buffer_climbs_out.gltf", bad)

    text = open(os.path.join(HERE, "models/lights.gltf")).read()
    with open(os.path.join(HERE, "bad/truncated.gltf"), "w") as f:
        f.write(text[: len(text) * 2 // 5])
    open(os.path.join(HERE, "bad/empty.gltf"), "w").close()

    rng = random.Random(7)
    with open(os.path.join(HERE, "bad/garbage.glb"), "wb") as f:
        f.write(bytes(rng.randrange(256) for _ in range(256)))
    with open(os.path.join(HERE, "bad/bad_header.glb"), "wb") as f:
        # Magic and version are fine, but the declared length (8) is shorter
        # than the header itself.
        f.write(b"glTF" + struct.pack("<II", 2, 8) + b"\0" * 24)


if __name__ == "__main__":
    main()
