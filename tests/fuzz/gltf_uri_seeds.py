#!/usr/bin/env python3
"""Seeds for fuzz_gltf that name external files (issue 21: a glTF reads only
files inside its own folder). Writes, under FOLDER:
  model/inside.bin    the fixture's buffer: a file the model may read
  model/link.bin      a link to ../secret.bin: inside by name, outside in fact
  secret.bin          7919 bytes of the float 12345.678: must never be read
and into CORPUS one .gltf and one .glb per URI below, each the fixture with
its buffer (and an image) pointed at the URI. fuzz_gltf, given FOLDER in
PENMIME_FUZZ_GLTF_DIR, parses inputs as FOLDER/model/fuzz.gltf and fails when
a secret value reaches a clip or a message says the secret's size.

usage: gltf_uri_seeds.py FOLDER CORPUS FIXTURE.gltf"""
import base64
import json
import os
import struct
import sys

folder, corpus, fixture = (os.path.abspath(a) for a in sys.argv[1:4])
model = os.path.join(folder, "model")
os.makedirs(model, exist_ok=True)
os.makedirs(corpus, exist_ok=True)

doc = json.load(open(fixture))
uri = doc["buffers"][0]["uri"]
inside = base64.b64decode(uri.split(",", 1)[1])
open(os.path.join(model, "inside.bin"), "wb").write(inside)
secret = struct.pack("<f", 12345.678) * (7919 // 4) + b"SEC"
open(os.path.join(folder, "secret.bin"), "wb").write(secret)
link = os.path.join(model, "link.bin")
if not os.path.lexists(link):
    os.symlink("../secret.bin", link)

uris = [
    "inside.bin", "./inside.bin", "link.bin", "../secret.bin", "%2e%2e/secret.bin",
    "..%2fsecret.bin", "%2E%2E%2Fsecret.bin", "model/../../secret.bin",
    os.path.join(folder, "secret.bin"), "file://" + os.path.join(folder, "secret.bin"),
    "/etc/passwd", "file:///etc/passwd", "http://127.0.0.1/secret.bin", "//host/share/x.bin",
    "C:\\secret.bin", "inside.bin?x=1", "inside.bin#frag", "",
]


def glb(text):
    body = text.encode()
    body += b" " * (-len(body) % 4)
    chunk = struct.pack("<I4s", len(body), b"JSON") + body
    return struct.pack("<4sII", b"glTF", 2, 12 + len(chunk)) + chunk


for k, u in enumerate(uris):
    d = json.loads(json.dumps(doc))
    d["buffers"][0]["uri"] = u
    d["images"] = [{"uri": "../secret.png"}]
    text = json.dumps(d)
    open(os.path.join(corpus, f"uri_{k:02d}.gltf"), "w").write(text)
    # A GLB whose JSON names an external buffer as well.
    open(os.path.join(corpus, f"uri_{k:02d}.glb"), "wb").write(glb(text))
