#!/usr/bin/env python3
"""rope_fly's scene.glb and viewer.html, the page opened from file:// in headless Chromium.

Flies the small room of fly_cli_test (rope_fly --no-render), checks scene.glb's nodes (and reads it
with `assimp info` when assimp-utils is installed), then screenshots viewer.html in several states
(URL parameters layers= and t=) with Chromium's own --screenshot and --dump-dom, with a dead proxy
so that any network request would fail. Checks: the page says "ready" and lists no error; the
canvas shows the mesh's, the rope path's and the trajectory's colours; hiding layers and moving the
timeline change the pixel counts as they should. Standard library only (PNG decoded with zlib).
Exit 77 (ctest: skipped) when there is no Chromium.
"""
import argparse
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

SKIP = 77


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def write_room(folder):
    # The room of tests/fly_cli_test.cc: 12 x 8 x 4 m with a pillar, a sealed chamber beside it.
    def box(out, base, lo, hi, inward):
        for i in range(8):
            out.append("v %g %g %g" % (hi[0] if i & 1 else lo[0], hi[1] if i & 2 else lo[1],
                                       hi[2] if i & 4 else lo[2]))
        quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
        for a, b, c, d in quads:
            if inward:
                b, d = d, b
            out.append("f %d %d %d" % (base + a, base + b, base + c))
            out.append("f %d %d %d" % (base + a, base + c, base + d))
        return base + 8
    lines = []
    base = box(lines, 1, (0, 0, 0), (12, 8, 4), True)
    base = box(lines, base, (5, 2, 0.6), (7, 6, 3.4), False)
    box(lines, base, (20, 0, 0), (23, 3, 3), True)
    with open(os.path.join(folder, "room.obj"), "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.join(folder, "room.yaml"), "w") as f:
        f.write("mesh: room.obj\nhome: [1, 4, 2]\nmission_end: [11, 4, 2]\n"
                "route:\n  - [3, 1, 2]\n  - [9, 1, 2]\n"
                "lidar:\n  preset: vlp-16\n  mount_tilt_deg: 90\n  mount_spin_rate_hz: 1.0\n"
                "  noise_sigma_m: 0.0\n  dropout_probability: 0.0\n"
                "uav:\n  radius_m: 0.2\n  safety_margin_m: 0.15\n  speed_mps: 2.0\n"
                "  max_speed_mps: 2.0\n  max_accel_mps2: 2.0\n"
                "map:\n  resolution_m: 0.1\n  unknown_is_blocked: true\n  max_clear_range_m: 15\n"
                "planner:\n  delta_m: 0.3\n  seed: 3\n  time_limit_s: 5\n")


def glb_json(path):
    with open(path, "rb") as f:
        data = f.read()
    magic, version, length = struct.unpack("<III", data[:12])
    if magic != 0x46546C67 or version != 2 or length != len(data):
        fail("%s: not a glTF 2.0 binary (magic %x, version %d)" % (path, magic, version))
    json_length, kind = struct.unpack("<II", data[12:20])
    if kind != 0x4E4F534A:
        fail(path + ": the first chunk is not JSON")
    return json.loads(data[20:20 + json_length])


def read_png(path):
    """(width, height, rows of RGB tuples' flat lists) for an 8-bit RGB or RGBA PNG."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        fail(path + ": not a PNG")
    pos, idat, width, height, color_type = 8, b"", 0, 0, 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, color_type, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or color_type not in (2, 6) or interlace != 0:
                fail("%s: PNG depth %d, colour type %d, interlace %d not handled" %
                     (path, depth, color_type, interlace))
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    bpp = 3 if color_type == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * bpp
    pixels = bytearray(width * height * 3)
    prev = bytearray(stride)
    for y in range(height):
        filt = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if filt == 1:
                line[i] = (line[i] + a) & 255
            elif filt == 2:
                line[i] = (line[i] + b) & 255
            elif filt == 3:
                line[i] = (line[i] + ((a + b) >> 1)) & 255
            elif filt == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        for x in range(width):
            pixels[3 * (y * width + x):3 * (y * width + x) + 3] = line[x * bpp:x * bpp + 3]
        prev = line
    return width, height, pixels


def srgb255(c):
    return tuple(round(v * 255) for v in c)


def count_near(pixels, colour, tolerance=12):
    r0, g0, b0 = colour
    n = 0
    for i in range(0, len(pixels), 3):
        if (abs(pixels[i] - r0) <= tolerance and abs(pixels[i + 1] - g0) <= tolerance and
                abs(pixels[i + 2] - b0) <= tolerance):
            n += 1
    return n


def count_rock(pixels):
    # The stope's colour (0.66, 0.60, 0.52) under the viewer's lights: a warm grey-brown, r > g > b.
    n = 0
    for i in range(0, len(pixels), 3):
        r, g, b = pixels[i], pixels[i + 1], pixels[i + 2]
        if r >= 40 and r > g > b and r - b >= 10 and (r - b) < 0.45 * r:
            n += 1
    return n


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rope-fly", required=True)
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    out = os.path.abspath(args.out)
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    write_room(out)
    flight = os.path.join(out, "flight")
    r = subprocess.run([args.rope_fly, "--world", os.path.join(out, "room.yaml"), "--no-render",
                        "--out", flight], capture_output=True, text=True)
    if r.returncode != 0:
        fail("rope_fly exited %d: %s" % (r.returncode, r.stderr[-2000:]))

    # ---- scene.glb ----
    glb = os.path.join(flight, "scene.glb")
    j = glb_json(glb)
    names = [n["name"] for n in j["nodes"]]
    for name in ("mesh", "map", "tree_a", "tree_b", "first_path", "rope_path", "trajectory",
                 "home", "mission_end"):
        if name not in names:
            fail("scene.glb has no node %s (nodes: %s)" % (name, names))
    materials = {m["name"]: m for m in j["materials"]}
    palette = {"rope_path": (1.0, 1.0, 1.0), "trajectory": (0.20, 0.75, 0.95),
               "tree_a": (0.10, 0.80, 0.20), "tree_b": (1.00, 0.35, 0.70),
               "first_path": (0.62, 0.62, 0.62), "home": (1.00, 0.82, 0.00),
               "mission_end": (0.70, 0.05, 0.20), "mesh": (0.66, 0.60, 0.52)}
    for name, colour in palette.items():
        got = materials[name]["extras"]["srgb"]
        if any(abs(a - b) > 1e-6 for a, b in zip(got, colour)):
            fail("material %s has colour %s, the renders' is %s" % (name, got, colour))
    traj = j["meshes"][j["nodes"][names.index("trajectory")]["mesh"]]["primitives"][0]
    if "_TIME" not in traj["attributes"] or "_CLEARANCE" not in traj["attributes"]:
        fail("the trajectory has no _TIME or _CLEARANCE: %s" % traj["attributes"])
    print("scene.glb: %d bytes, nodes %s" % (os.path.getsize(glb), names))
    assimp = shutil.which("assimp")
    if assimp:
        r = subprocess.run([assimp, "info", glb], capture_output=True, text=True)
        if r.returncode != 0 or "Nodes:" not in r.stdout:
            fail("assimp info %s failed: %s %s" % (glb, r.stdout[-1500:], r.stderr[-1500:]))
        for name in ("mesh", "rope_path", "trajectory"):
            if name not in r.stdout:
                fail("assimp info does not list node %s:\n%s" % (name, r.stdout[-3000:]))
        print("assimp info: reads %d nodes" % len(names))
    else:
        print("assimp info: not installed (assimp-utils), the GLB check above only")

    # ---- viewer.html in Chromium ----
    viewer = os.path.join(flight, "viewer.html")
    if not os.path.exists(viewer):
        fail("no viewer.html")
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if not chromium:
        print("SKIP: no chromium on this machine (apt-get install chromium): viewer.html not opened")
        return SKIP

    def chrome(extra, query):
        profile = tempfile.mkdtemp(prefix="rope-chromium-")
        try:
            cmd = [chromium, "--headless", "--no-sandbox", "--disable-gpu",
                   "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--disable-quic",
                   "--no-first-run", "--disable-background-networking",
                   "--disable-component-update", "--disable-sync", "--disable-extensions",
                   "--proxy-server=socks5://127.0.0.1:9", "--user-data-dir=" + profile,
                   "--window-size=1200,800", "--hide-scrollbars", "--virtual-time-budget=20000"]
            cmd += extra + ["file://" + viewer + query]
            return subprocess.run(cmd, capture_output=True, text=True, timeout=180)
        finally:
            shutil.rmtree(profile, ignore_errors=True)

    def state(tag, query):
        png = os.path.join(out, tag + ".png")
        r = chrome(["--screenshot=" + png], query)
        if not os.path.exists(png):
            fail("chromium wrote no screenshot for %s: %s" % (query, r.stderr[-2000:]))
        dom = chrome(["--dump-dom"], query).stdout
        with open(os.path.join(out, tag + ".html"), "w") as f:
            f.write(dom)
        if 'data-status="ready"' not in dom:
            start = dom.find('id="errors"')
            fail("%s: the page is not ready: %s" % (query, dom[start:start + 2000]))
        start = dom.find('<div id="errors">')
        end = dom.find("</div>", start)
        if start < 0 or dom[start + len('<div id="errors">'):end].strip():
            fail("%s: the page reports errors: %s" % (query, dom[start:end]))
        width, height, full_px = read_png(png)
        # The canvas alone: right of the side panel (310 px), above the timeline (42 px) and
        # below the text read-out in its top-left corner.
        px = bytearray()
        for y in range(120, height - 44):
            px += full_px[3 * (y * width + 312):3 * (y * width + width)]
        counts = {"rope_path": count_near(px, srgb255(palette["rope_path"]), 6),
                  "trajectory": count_near(px, srgb255(palette["trajectory"])),
                  "tree_b": count_near(px, srgb255(palette["tree_b"])),
                  "mesh": count_rock(px)}
        print("%-12s %-40s %s" % (tag, query, counts))
        return counts

    full = state("default", "?aa=0")
    mesh_only = state("mesh_only", "?aa=0&layers=mesh")
    paths_only = state("paths_only", "?aa=0&layers=paths,trajectory")
    early = state("t_0.2", "?aa=0&layers=paths,trajectory&t=0.2")

    if full["mesh"] < 2000:
        fail("the mesh's colour covers %d pixels of the default view" % full["mesh"])
    # In the default view the rope path runs along the trajectory, behind the map and the trees
    # in places, so how much of it shows depends on the planner's path (a small part of it); the
    # whole of it is checked with layers=paths,trajectory below.
    if full["rope_path"] < 20 or full["trajectory"] < 60:
        fail("the rope path (%d px) or the trajectory (%d px) is not drawn" %
             (full["rope_path"], full["trajectory"]))
    if mesh_only["rope_path"] > 5 or mesh_only["trajectory"] > 5 or mesh_only["tree_b"] > 5:
        fail("layers=mesh still draws paths: %s" % mesh_only)
    if mesh_only["mesh"] < 2000:
        fail("layers=mesh draws no mesh: %s" % mesh_only)
    if paths_only["mesh"] > 0.1 * full["mesh"]:
        fail("layers=paths,trajectory still draws the mesh: %s" % paths_only)
    if paths_only["rope_path"] < 60 or paths_only["trajectory"] < 60:
        fail("layers=paths,trajectory lacks a path: %s" % paths_only)
    if not early["trajectory"] < 0.8 * paths_only["trajectory"]:
        fail("t=0.2 draws as much trajectory (%d px) as t=1 (%d px)" %
             (early["trajectory"], paths_only["trajectory"]))
    print("viewer.html: %d bytes; all states as expected" % os.path.getsize(viewer))
    return 0


if __name__ == "__main__":
    sys.exit(main())
