"""CI check of `ratmotion view`: opens the page in headless Chromium from the file system,
and checks that it drew the motion, that moving the slider changes the picture and that
no script error occurred; takes a screenshot and checks that it is not blank.

Usage: python ci.py PATH/TO/ratmotion WORKDIR [SCREENSHOT.png]
"""

import json
import os
import re
import struct
import subprocess
import sys
import tempfile
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def fail(message):
    print("FAIL:", message)
    sys.exit(1)


def chromium(*args):
    # the flags the machine's network needs (no background connections) and root needs
    flags = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
             "--disable-background-networking", "--disable-component-update", "--disable-sync",
             f"--user-data-dir={tempfile.mkdtemp()}", "--window-size=1000,700",
             "--virtual-time-budget=4000"]
    done = subprocess.run(["chromium", *flags, *args], capture_output=True, text=True, timeout=120)
    return done.stdout


def png_ink(path):
    """The share of pixels that are not near-white in an 8-bit RGB(A) PNG."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        fail(f"{path} is not a PNG")
    pos, idat, width, height, channels = 8, b"", 0, 0, 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            channels = {2: 3, 6: 4}.get(colour, 0)
            if depth != 8 or channels == 0:
                fail(f"{path}: unexpected PNG format (depth {depth}, colour type {colour})")
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * channels
    previous = bytearray(stride)
    ink = 0
    for row in range(height):
        f = raw[row * (stride + 1)]
        line = bytearray(raw[row * (stride + 1) + 1:(row + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = previous[i]
            c = previous[i - channels] if i >= channels else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        for x in range(width):
            r, g, bl = line[x * channels:x * channels + 3]
            if r < 240 or g < 240 or bl < 240:
                ink += 1
        previous = line
    return ink / (width * height)


def main():
    binary, work = sys.argv[1], sys.argv[2]
    shot = sys.argv[3] if len(sys.argv) > 3 else os.path.join(work, "view.png")
    os.makedirs(work, exist_ok=True)
    motion = os.path.join(work, "motion.json")
    page = os.path.join(work, "view.html")
    five = os.path.join(ROOT, "docs", "figures", "five-positions.json")
    for args in (["fit", five, "--method", "deg5", "-o", motion],
                 ["view", motion, "--point", "1,0.5,-0.5", "-o", page]):
        done = subprocess.run([binary, *args], capture_output=True, text=True)
        if done.returncode != 0:
            fail(f"ratmotion {' '.join(args)}: {done.stderr.strip()}")
    html = open(page).read()
    if re.search(r"<script[^>]+src=|https?://", html):
        fail("the page refers to something outside itself")
    dom = chromium("--dump-dom", "file://" + os.path.abspath(page) + "#selftest")
    found = re.search(r'<pre id="selftest">([^<]*)</pre>', dom)
    if not found or not found.group(1):
        fail("the page's self-test did not run (no script ran, or it failed before the end)")
    result = json.loads(found.group(1))
    if result["errors"]:
        fail(f"script errors: {result['errors']}")
    if not result["finite"]:
        fail("the centre path has non-finite points")
    area = result["width"] * result["height"]
    for key in ("start", "middle"):
        if result[key]["ink"] < 0.003 * area:
            fail(f"almost nothing drawn at the {key} ({result[key]['ink']} of {area} pixels)")
    if result["start"]["hash"] == result["middle"]["hash"]:
        fail("moving the slider did not change the picture")
    # a motion with times: the slider runs in time
    timed_in, timed_motion, timed_page = (os.path.join(work, n) for n in ("timed.json", "timed.motion.json", "timed.html"))
    data = json.load(open(five))
    for p, t in zip(data["positions"], [0.0, 1.0, 2.5, 3.0, 4.0]):
        p["time"] = t
        p.pop("velocity_quaternion", None)
        p.pop("angular_velocity", None)
    json.dump(data, open(timed_in, "w"))
    for args in (["fit", timed_in, "-o", timed_motion], ["view", timed_motion, "-o", timed_page]):
        done = subprocess.run([binary, *args], capture_output=True, text=True)
        if done.returncode != 0:
            fail(f"ratmotion {' '.join(args)}: {done.stderr.strip()}")
    found = re.search(r'<pre id="selftest">([^<]*)</pre>',
                      chromium("--dump-dom", "file://" + os.path.abspath(timed_page) + "#selftest"))
    timed = json.loads(found.group(1)) if found and found.group(1) else None
    if not timed or timed["errors"] or not timed["timed"] or timed["start"]["hash"] == timed["middle"]["hash"]:
        fail(f"the viewer of a timed motion: {timed}")
    # the page's time map is the library's: u at the middle time against `sample --dt`
    done = subprocess.run([binary, "sample", timed_motion, "--dt", "2"], capture_output=True, text=True)
    rows = [line.split(",") for line in done.stdout.strip().splitlines()[1:]]
    if done.returncode != 0 or len(rows) != 3 or float(rows[1][0]) != 2.0:
        fail(f"ratmotion sample --dt 2: {done.stderr.strip()} {rows}")
    if abs(float(rows[1][1]) - timed["u_middle"]) > 1e-12:
        fail(f"the viewer's u at time 2 is {timed['u_middle']}, the library's {rows[1][1]}")
    chromium(f"--screenshot={shot}", "file://" + os.path.abspath(page))
    if not os.path.exists(shot):
        fail("no screenshot")
    ink = png_ink(shot)
    if ink < 0.005:
        fail(f"the screenshot is blank ({ink:.2%} of the pixels drawn)")
    print(f"ok: the viewer drew {result['start']['ink']} and {result['middle']['ink']} pixels at u = 0 and N/2, "
          f"no script errors; screenshot {shot}: {ink:.1%} of the pixels drawn; timed: u(2) = {timed['u_middle']} as the library's")


main()
