#!/usr/bin/env python3
"""Checks `penmime fk` against a second, independent forward kinematics.

Written from the file formats alone (BVH; glTF 2.0 / GLB) with nothing but
Python's standard library, so that it shares no code and no maths library with
penmime. For each clip of FILE it compares every joint of every K-th frame:

  * `penmime fk --raw`: the file's own units and axes, against this FK;
  * `penmime fk`: metres in the DESIGN §2 frame, against this FK mapped by the
    units and axes that `penmime inspect --json` reports.

Exits 1 (listing the worst joints) when any position differs by more than the
tolerance (default 1 mm, in metres for the normalised output and in file units
converted to metres for the raw output).

usage: independent_fk.py PENMIME FILE [--every K] [--tolerance METRES] [--units M]
"""

import argparse
import json
import math
import struct
import subprocess
import sys

# ---------------------------------------------------------------- small maths
# Matrices are 4x4 row-major lists of lists; quaternions are (x, y, z, w).


def mat_mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def translation(t):
    return [[1, 0, 0, t[0]], [0, 1, 0, t[1]], [0, 0, 1, t[2]], [0, 0, 0, 1]]


def scaling(s):
    return [[s[0], 0, 0, 0], [0, s[1], 0, 0], [0, 0, s[2], 0], [0, 0, 0, 1]]


def axis_rotation(axis, degrees):
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    if axis == "X":
        return [[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]]
    if axis == "Y":
        return [[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1]]
    return [[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]


def quaternion_matrix(q):
    x, y, z, w = q
    n = math.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = x / n, y / n, z / n, w / n
    return [
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w), 0],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w), 0],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y), 0],
        [0, 0, 0, 1],
    ]


def slerp(a, b, u):
    dot = sum(p * q for p, q in zip(a, b))
    if dot < 0:
        b, dot = [-v for v in b], -dot
    if dot > 0.9995:
        r = [p + u * (q - p) for p, q in zip(a, b)]
    else:
        theta = math.acos(dot)
        sa, sb = math.sin((1 - u) * theta), math.sin(u * theta)
        r = [(sa * p + sb * q) / math.sin(theta) for p, q in zip(a, b)]
    n = math.sqrt(sum(v * v for v in r))
    return [v / n for v in r]


def origin(m):
    return (m[0][3], m[1][3], m[2][3])


# ------------------------------------------------------------------------ BVH


def bvh_world_positions(path):
    """[frame -> {joint: (x, y, z)}] in the file's units and axes."""
    tokens = open(path, encoding="utf-8").read().split()
    pos = 0
    joints = []  # dicts: name, parent, offset, channels

    def take():
        nonlocal pos
        pos += 1
        return tokens[pos - 1]

    def read_joint(parent):
        name = take()
        assert take() == "{"
        joint = {"name": name, "parent": parent, "channels": []}
        joints.append(joint)
        index = len(joints) - 1
        while True:
            word = take()
            if word == "OFFSET":
                joint["offset"] = [float(take()) for _ in range(3)]
            elif word == "CHANNELS":
                joint["channels"] = [take() for _ in range(int(take()))]
            elif word == "JOINT":
                read_joint(index)
            elif word == "End":
                take()  # Site
                assert take() == "{" and take() == "OFFSET"
                offset = [float(take()) for _ in range(3)]
                assert take() == "}"
                joints.append({"name": name + "_end", "parent": index, "offset": offset, "channels": []})
            elif word == "}":
                return

    assert take() == "HIERARCHY" and take() == "ROOT"
    read_joint(-1)
    assert take() == "MOTION" and take() == "Frames:"
    frame_count = int(take())
    assert take() == "Frame" and take() == "Time:"
    take()
    frames = []
    for _ in range(frame_count):
        world = []
        positions = {}
        for joint in joints:
            offset = list(joint["offset"])
            rotation = translation((0, 0, 0))
            for channel in joint["channels"]:
                value = float(take())
                axis, kind = channel[0], channel[1:]
                if kind == "position":
                    offset["XYZ".index(axis)] = value
                else:
                    rotation = mat_mul(rotation, axis_rotation(axis, value))
            local = mat_mul(translation(offset), rotation)
            m = local if joint["parent"] < 0 else mat_mul(world[joint["parent"]], local)
            world.append(m)
            positions[joint["name"]] = origin(m)
        frames.append(positions)
    return frames


# ----------------------------------------------------------------------- glTF

COMPONENT = {5120: ("b", 127.0), 5121: ("B", 255.0), 5122: ("h", 32767.0), 5123: ("H", 65535.0),
             5125: ("I", None), 5126: ("f", None)}
WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}


def load_gltf(path):
    data = open(path, "rb").read()
    if data[:4] == b"glTF":
        json_length = struct.unpack_from("<I", data, 12)[0]
        document = json.loads(data[20:20 + json_length])
        at = 20 + json_length
        binary = data[at + 8:at + 8 + struct.unpack_from("<I", data, at)[0]] if at < len(data) else b""
        buffers = [binary]
    else:
        import base64
        document = json.loads(data)
        buffers = []
        for buffer in document.get("buffers", []):
            uri = buffer["uri"]
            if uri.startswith("data:"):
                buffers.append(base64.b64decode(uri.split(",", 1)[1]))
            else:
                buffers.append(open(path.rsplit("/", 1)[0] + "/" + uri, "rb").read())
    return document, buffers


def read_accessor(document, buffers, index):
    accessor = document["accessors"][index]
    view = document["bufferViews"][accessor["bufferView"]]
    code, divisor = COMPONENT[accessor["componentType"]]
    width = WIDTH[accessor["type"]]
    size = struct.calcsize("<" + code)
    stride = view.get("byteStride") or size * width
    start = view.get("byteOffset", 0) + accessor.get("byteOffset", 0)
    buffer = buffers[view["buffer"]]
    out = []
    for i in range(accessor["count"]):
        values = struct.unpack_from("<%d%s" % (width, code), buffer, start + i * stride)
        if divisor and accessor.get("normalized"):
            values = tuple(max(v / divisor, -1.0) for v in values)
        out.append(values if width > 1 else values[0])
    return out


def sample(times, values, interpolation, path, t):
    """The sampler's value at time t (glTF 2.0 §3.11 Animations, Appendix C)."""
    cubic = interpolation == "CUBICSPLINE"
    key = lambda i: values[3 * i + 1] if cubic else values[i]
    if t <= times[0]:
        return list(key(0))
    if t >= times[-1]:
        return list(key(len(times) - 1))
    i = max(k for k in range(len(times) - 1) if times[k] <= t)
    dt = times[i + 1] - times[i]
    u = (t - times[i]) / dt
    if interpolation == "STEP":
        return list(key(i))
    if cubic:
        p0, m0 = values[3 * i + 1], values[3 * i + 2]
        p1, m1 = values[3 * (i + 1) + 1], values[3 * (i + 1)]
        h = (2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u, -2 * u**3 + 3 * u**2, u**3 - u**2)
        r = [h[0] * a + h[1] * dt * b + h[2] * c + h[3] * dt * d for a, b, c, d in zip(p0, m0, p1, m1)]
        if path == "rotation":
            n = math.sqrt(sum(v * v for v in r))
            r = [v / n for v in r]
        return r
    if path == "rotation":
        return slerp(key(i), key(i + 1), u)
    return [a + u * (b - a) for a, b in zip(key(i), key(i + 1))]


def gltf_world_positions(path):
    document, buffers = load_gltf(path)
    nodes = document["nodes"]
    skin_joints = document["skins"][0]["joints"]
    parent = {}
    for index, node in enumerate(nodes):
        for child in node.get("children", []):
            parent[child] = index

    def rest(index):
        node = nodes[index]
        if "matrix" in node:
            m = node["matrix"]  # column-major
            return {"matrix": [[m[c * 4 + r] for c in range(4)] for r in range(4)]}
        return {"translation": node.get("translation", [0, 0, 0]),
                "rotation": node.get("rotation", [0, 0, 0, 1]),
                "scale": node.get("scale", [1, 1, 1])}

    def local(trs):
        if "matrix" in trs:
            return trs["matrix"]
        return mat_mul(mat_mul(translation(trs["translation"]), quaternion_matrix(trs["rotation"])),
                       scaling(trs["scale"]))

    animations = document.get("animations", [])
    names = [a.get("name") or "animation%d" % i for i, a in enumerate(animations)]

    def clip(name):
        """The animations behind penmime's clip `name`: one by name, all of them for
        the one clip penmime merges a file's unnamed per-joint animations into,
        none for the rest pose of a file without animations."""
        if name in names:
            return [animations[names.index(name)]]
        return animations if name == "animation" else []

    def model(name):
        channels = []
        for animation in clip(name):
            for channel in animation["channels"]:
                sampler = animation["samplers"][channel["sampler"]]
                target = channel["target"]
                # penmime documents that channels of nodes outside the skeleton are ignored.
                if target.get("path") not in ("translation", "rotation", "scale") or target.get("node") not in skin_joints:
                    continue
                channels.append((target["node"], target["path"], sampler.get("interpolation", "LINEAR"),
                                 read_accessor(document, buffers, sampler["input"]),
                                 read_accessor(document, buffers, sampler["output"])))
        return channels, rest, local, parent, nodes, skin_joints

    return model


def joint_names(nodes, skin_joints):
    """penmime's joint names: the node's, "node<index>" when unnamed, "_<index>" on repeats."""
    used = set()
    for j in skin_joints:
        name = nodes[j].get("name") or "node%d" % j
        if name in used:
            name += "_%d" % j
        used.add(name)
        yield name, j


def gltf_frames(model, times):
    channels, rest, local, parent, nodes, skin_joints = model
    frames = []
    for t in times:
        trs = {i: rest(i) for i in range(len(nodes))}
        for node, path, interpolation, keys, values in channels:
            if "matrix" not in trs[node]:
                trs[node][path] = sample(keys, values, interpolation, path, t)
        world = {}

        def world_of(i):
            if i not in world:
                m = local(trs[i])
                world[i] = m if i not in parent else mat_mul(world_of(parent[i]), m)
            return world[i]

        frames.append({name: origin(world_of(j)) for name, j in joint_names(nodes, skin_joints)})
    return frames


# ---------------------------------------------------------------- comparison


def run_penmime(penmime, *args):
    result = subprocess.run([penmime, *args], capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit("penmime %s failed: %s" % (" ".join(args), result.stderr.strip()))
    return result.stdout


def world_mapping(info):
    """The rotation and scale that take file coordinates to the DESIGN §2 frame."""
    axis = lambda name: [(-1 if name[0] == "-" else 1) * (c == name[1]) for c in "XYZ"]
    up, forward = axis(info["axes"]["up"]), axis(info["axes"]["forward"])
    right = [up[1] * forward[2] - up[2] * forward[1], up[2] * forward[0] - up[0] * forward[2],
             up[0] * forward[1] - up[1] * forward[0]]
    return [right, up, forward], info["units"]["metres_per_unit"]


def compare(label, ours, theirs, scale, tolerance, worst):
    for frame, (expected, line) in enumerate(zip(ours, theirs)):
        for name, position in line["joints"].items():
            if name not in expected:
                worst.append((math.inf, label, line["frame"], name + " (not in the file)"))
                continue
            error = math.dist(position, expected[name]) * scale
            if error > tolerance:
                worst.append((error, label, line["frame"], name))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("penmime")
    parser.add_argument("file")
    parser.add_argument("--every", type=int, default=1, help="check every K-th frame")
    parser.add_argument("--tolerance", type=float, default=0.001, help="metres")
    parser.add_argument("--units", help="passed on to penmime (files whose units it cannot detect)")
    args = parser.parse_args()

    options = ["--units", args.units] if args.units else []
    info = json.loads(run_penmime(args.penmime, "inspect", "--json", *options, args.file))
    rotation, metres_per_unit = world_mapping(info)
    is_gltf = info["format"] == "gltf"
    gltf_model = gltf_world_positions(args.file) if is_gltf else None
    bvh_frames = None if is_gltf else bvh_world_positions(args.file)
    worst, checked = [], 0
    for clip in info["clips"]:
        name = clip["name"]
        raw = [json.loads(l) for l in run_penmime(args.penmime, "fk", "--raw", "--clip", name, args.file).splitlines()]
        normalised = [json.loads(l) for l in run_penmime(args.penmime, "fk", *options, "--clip", name, args.file).splitlines()]
        if len(raw) != clip["frames"] or len(normalised) != clip["frames"]:
            sys.exit("%s: clip %s has %d frames but fk printed %d" % (args.file, name, clip["frames"], len(raw)))
        picked = list(range(0, clip["frames"], args.every))
        raw, normalised = [raw[k] for k in picked], [normalised[k] for k in picked]
        if is_gltf:
            expected = gltf_frames(gltf_model(name), [line["t"] for line in raw])
        else:
            expected = [bvh_frames[k] for k in picked]
        mapped = [{j: [metres_per_unit * sum(r[i] * p[i] for i in range(3)) for r in rotation]
                   for j, p in frame.items()} for frame in expected]
        compare(name + " --raw", expected, raw, metres_per_unit, args.tolerance, worst)
        compare(name, mapped, normalised, 1.0, args.tolerance, worst)
        checked += sum(len(line["joints"]) for line in raw) * 2
    if worst:
        worst.sort(reverse=True)
        for error, label, frame, joint in worst[:10]:
            print("%s: clip %s frame %d joint %s differs by %.4f m" % (args.file, label, frame, joint, error))
        print("%d of %d joint positions differ by more than %.4f m" % (len(worst), checked, args.tolerance))
        return 1
    print("%s: %d joint positions agree within %.4f m" % (args.file, checked, args.tolerance))
    return 0


if __name__ == "__main__":
    sys.exit(main())
