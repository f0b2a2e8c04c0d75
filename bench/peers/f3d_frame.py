#!/usr/bin/env python3
"""Drive f3d (Debian's 1.3.1) on a tileshade scene file; see f3d_frame.sh, which runs this
under xvfb-run.

    python3 f3d_frame.py SCENE.toml OUT.png [--frames N] [--json out.json]

Runs `f3d --output OUT.png ...` N times (default 5), each a whole process (load OBJ,
render one frame, write the PNG), and reports the wall time of each as JSON
{peer: "f3d", f3d_version, vtk_version, process_s: [...], median_s, ...}.

Matched: mesh (one OBJ, its `vn` normals), image size, background, camera (eye ->
--camera-position, target -> --camera-focal-point, up -> --camera-view-up,
fov_y -> --camera-view-angle, vertical as in VTK), colour (--color: the mesh's
diffuse colour k_d O_d, or --color R,G,B, e.g. 0.8,0.35,0.25 for the torus' O_d),
no FXAA/SSAO/tone mapping (f3d's defaults, config file skipped with --dry-run,
--geometry-only so the OBJ importer's white material does not replace --color).
Not matched (f3d 1.3.1 has no options for them): the lights (f3d lights every scene with
its own fixed set of lights, a VTK light kit by the look of the torus' four highlights;
no --light-intensity, no way to give a positional light), the material model (PBR base colour/roughness/metallic, not Phong ambient/
diffuse/specular/shininess: the defaults roughness 0.3, metallic 0 are kept), near/far
(no option; f3d sets its own clipping range), the ambient term, mesh transforms,
several meshes, shading flat/gouraud (f3d interpolates per pixel). So coverage matches
tileshade's exactly; colours do not.
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import time
import tomllib


def die(msg):
    sys.exit(f"f3d_frame.py: {msg}")


def vec(v):
    return ",".join(repr(float(x)) for x in v)


def main():
    ap = argparse.ArgumentParser(description="time f3d on a tileshade scene")
    ap.add_argument("scene")
    ap.add_argument("out")
    ap.add_argument("--frames", type=int, default=5, help="f3d processes to time (5)")
    ap.add_argument("--json", help="write the timings here")
    ap.add_argument("--f3d", default="f3d", help="f3d binary")
    ap.add_argument("--color", help="R,G,B for f3d's --color (default: the diffuse colour)")
    a = ap.parse_args()
    with open(a.scene, "rb") as f:
        sc = tomllib.load(f)
    meshes = sc.get("mesh", [])
    if len(meshes) != 1 or "path" not in meshes[0]:
        die("exactly one [[mesh]] with path = OBJ is supported")
    m = meshes[0]
    for k in ("scale", "rotate_degrees", "translate"):
        if k in m:
            die(f"mesh.{k} has no f3d counterpart")
    obj = os.path.join(os.path.dirname(os.path.abspath(a.scene)), m["path"])
    if "camera" not in sc:
        die("the scene needs a [camera]")
    c = sc["camera"]
    img = sc.get("image", {})
    w, h = int(img.get("width", 800)), int(img.get("height", 600))
    diffuse = m.get("material", {}).get("diffuse", [0.8, 0.8, 0.8])
    color = [float(x) for x in a.color.split(",")] if a.color else diffuse
    args = [
        a.f3d, "--dry-run", "--geometry-only", "--quiet",
        f"--output={a.out}",
        f"--resolution={w},{h}",
        f"--bg-color={vec(img.get('background', [0.1, 0.1, 0.1]))}",
        f"--color={vec(color)}",
        f"--camera-position={vec(c['eye'])}",
        f"--camera-focal-point={vec(c['target'])}",
        f"--camera-view-up={vec(c.get('up', [0, 1, 0]))}",
        f"--camera-view-angle={float(c.get('fov_y', 40))!r}",
        obj,
    ]
    ver = subprocess.run([a.f3d, "--version"], capture_output=True, text=True).stdout
    f3d_version = (re.search(r"Version: ([^\s]+?)\.?\s", ver) or re.search(r"f3d (\S+)", ver))
    vtk_version = re.search(r"VTK version: (\S+)", ver)
    times = []
    for _ in range(max(1, a.frames)):
        t = time.perf_counter()
        r = subprocess.run(args, capture_output=True, text=True)
        times.append(time.perf_counter() - t)
        if r.returncode != 0 or not os.path.exists(a.out):
            die(f"f3d failed ({r.returncode}): {r.stderr.strip()[-2000:]}")
    res = {
        "peer": "f3d",
        "f3d_version": f3d_version.group(1) if f3d_version else None,
        "vtk_version": vtk_version.group(1) if vtk_version else None,
        "scene": a.scene,
        "command": " ".join(args),
        "process_s": [round(x, 3) for x in times],
        "median_s": round(statistics.median(times), 3),
        "width": w,
        "height": h,
    }
    text = json.dumps(res, indent=1)
    if a.json:
        with open(a.json, "w") as f:
            f.write(text + "\n")
    print(text)


if __name__ == "__main__":
    main()
