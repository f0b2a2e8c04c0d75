# pip install pyvista   (into a venv: python3 -m venv $HOME/.venvs/tileshade-peers && $HOME/.venvs/tileshade-peers/bin/pip install pyvista)
"""Render a tileshade scene file with PyVista/VTK offscreen and time it.

    GALLIUM_DRIVER=llvmpipe LP_NUM_THREADS=2 python pyvista_frame.py SCENE.toml \
        [--frames N] [--out img.png] [--json out.json]

One warm-up frame (the first image, read back: process_s is the time from process start
to then), then N timed frames (ren_win.Render() + glFinish, wall time each).

The scene is mapped onto VTK's OpenGL2 model so the images agree with tileshade's:
  tileshade  I = I_a k_a O_d + sum f_att I_p [k_d O_d (N.L) + k_s O_s (R.V)^n]
  VTK        C = ka Ca + sum att Lc [kd Cd (N.L) + ks Cs (R.V)^n]   (Phong R.V, gated on N.L>0)
so  Ambient = 1, AmbientColor = I_a * k_a   (VTK's OpenGL2 shader ignores the renderer's
and the lights' ambient), Diffuse = 1, DiffuseColor = k_d, Specular = 1,
SpecularColor = k_s, SpecularPower = n; each light a scene light, Color * Intensity = I_p,
positional with ConeAngle 180 (no spot), AttenuationValues = (c1, c2, c3) (VTK has no
min(1, .): identical for [1, 0, 0]). No light kit, no MSAA/FXAA/SSAO/tone mapping/gamma.
Supported: [[mesh]] path = OBJ (normals from `vn`, else area-weighted over welded
positions as tileshade does), shading, scale/rotate_degrees/translate, material,
cull_back_faces, [camera] (required), [[light]] (required), [image]. Not supported (an
error): sphere/plane meshes, [depth_cue], scenes without [camera] or [[light]]. MTL
materials are not read (the default material 0.8/0.8/0.3, n = 32, then `material`).
"""
import time

T0 = time.perf_counter()

import argparse
import json
import os
import statistics
import sys
import tomllib

os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")  # no X needed

import numpy as np
import pyvista as pv
import vtk


def process_age_s():
    """Seconds since this process started (Linux /proc; else since the script's top)."""
    try:
        with open("/proc/self/stat") as f:
            start_ticks = int(f.read().rsplit(")", 1)[1].split()[19])
        with open("/proc/uptime") as f:
            up = float(f.read().split()[0])
        return up - start_ticks / os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError, IndexError):
        return time.perf_counter() - T0


def die(msg):
    sys.exit(f"pyvista_frame.py: {msg}")


def rot(axis, deg):
    c, s = np.cos(np.radians(deg)), np.sin(np.radians(deg))
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    m = np.eye(3)
    m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c
    return m


def area_weighted_normals(points, faces):
    """tileshade's computed normals (src/scene/normals.rs): area-weighted face normals
    summed over welded positions."""
    # In f32 and in tileshade's order (triangle by triangle, corner by corner), so that
    # faces that cancel (the dragon has some) leave the same rounding residue.
    points = np.asarray(points, dtype=np.float32) + np.float32(0.0)  # -0 welds with +0
    _, weld = np.unique(points, axis=0, return_inverse=True)
    weld = weld.reshape(-1)
    p = points[faces]
    e1, e2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    fn = np.stack([e1[:, 1] * e2[:, 2] - e2[:, 1] * e1[:, 2],
                   e1[:, 2] * e2[:, 0] - e2[:, 2] * e1[:, 0],
                   e1[:, 0] * e2[:, 1] - e2[:, 0] * e1[:, 1]], axis=1)  # |fn| = 2 * area
    fn[~np.isfinite(fn).all(axis=1)] = 0.0
    acc = np.zeros((weld.max() + 1, 3), dtype=np.float32)
    np.add.at(acc, weld[faces].reshape(-1), np.repeat(fn, 3, axis=0))  # sequential
    # tileshade's fallbacks where the sum is zero: the first non-degenerate face at the
    # position (in file order), else +Z.
    first = np.full(len(acc), len(faces))
    good = np.nonzero(np.linalg.norm(fn, axis=1) > 0)[0]
    for k in range(3):
        np.minimum.at(first, weld[faces[good, k]], good)
    length = np.linalg.norm(acc, axis=1)
    bad = ~(length > 0)
    has_face = first < len(faces)
    acc[bad & has_face] = fn[first[bad & has_face]]
    acc[bad & ~has_face] = [0.0, 0.0, 1.0]
    acc = acc.astype(np.float64)
    n = acc / np.linalg.norm(acc, axis=1, keepdims=True)
    return n[weld]


def load_mesh(m, scene_dir):
    if "path" not in m:
        die("only [[mesh]] path = OBJ is supported (no sphere/plane)")
    path = os.path.join(scene_dir, m["path"])
    mesh = pv.read(path)  # vtkOBJReader: `vn` -> point array "Normals"
    if not isinstance(mesh, pv.PolyData):
        mesh = mesh.extract_surface()
    mesh = mesh.triangulate()
    pts = np.asarray(mesh.points, dtype=np.float64)
    normals = mesh.point_data.get("Normals")
    if normals is None:
        if "crease_angle" in m:
            print("pyvista_frame.py: warning: crease_angle ignored", file=sys.stderr)
        faces = mesh.faces.reshape(-1, 4)[:, 1:]
        normals = area_weighted_normals(pts, faces)
    normals = np.asarray(normals, dtype=np.float64)
    # object-to-world: translate . Rz . Ry . Rx . scale (tileshade's order)
    sc = m.get("scale", 1.0)
    sc = np.array([sc] * 3 if isinstance(sc, (int, float)) else sc, dtype=np.float64)
    rx, ry, rz = m.get("rotate_degrees", [0, 0, 0])
    lin = rot(2, rz) @ rot(1, ry) @ rot(0, rx) @ np.diag(sc)
    tr = np.array(m.get("translate", [0, 0, 0]), dtype=np.float64)
    if not (np.allclose(lin, np.eye(3)) and not tr.any()):
        pts = pts @ lin.T + tr
        normals = normals @ np.linalg.inv(lin)  # (M^-1)^T n, as rows
        normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    mesh.points = pts
    mesh.point_data.set_array(normals.astype(np.float32), "Normals")
    mesh.point_data.active_normals_name = "Normals"
    return mesh


def setup(scene_path, args):
    with open(scene_path, "rb") as f:
        sc = tomllib.load(f)
    scene_dir = os.path.dirname(os.path.abspath(scene_path))
    if "depth_cue" in sc:
        die("[depth_cue] has no VTK counterpart here")
    if "camera" not in sc:
        die("the scene needs a [camera] (tileshade's automatic framing is not reproduced)")
    lights = sc.get("light")
    if lights is None:
        die("the scene needs [[light]]s (tileshade's default lights are not reproduced)")
    img = sc.get("image", {})
    w, h = int(img.get("width", 800)), int(img.get("height", 600))
    if args.size:
        w, h = map(int, args.size.lower().split("x"))
    bg = img.get("background", [0.1, 0.1, 0.1])
    i_a = np.array(sc.get("ambient", [0.2, 0.2, 0.2]), dtype=np.float64)

    pv.global_theme.multi_samples = 0
    pv.global_theme.anti_aliasing = None
    pl = pv.Plotter(off_screen=True, window_size=(w, h), lighting="none")
    pl.disable_anti_aliasing()
    pl.ren_win.SetMultiSamples(0)
    pl.set_background(bg)
    ren = pl.renderer
    ren.RemoveAllLights()
    ren.SetAutomaticLightCreation(False)
    ren.SetTwoSidedLighting(False)  # tileshade lights back faces with their own normals
    ren.SetUseFXAA(False)
    ren.SetUseDepthPeeling(False)
    ren.SetAmbient(0.0, 0.0, 0.0)  # unused by OpenGL2's shader; zero to be sure

    triangles = 0
    for m in sc.get("mesh", []):
        mesh = load_mesh(m, scene_dir)
        triangles += mesh.n_cells
        actor = pl.add_mesh(mesh, lighting=True, smooth_shading=False, pbr=False,
                            show_scalar_bar=False)
        mat = {"ambient": [0.8] * 3, "diffuse": [0.8] * 3, "specular": [0.3] * 3,
               "shininess": 32.0}
        o = m.get("material", {})
        if "diffuse" in o and "ambient" not in o:
            mat["ambient"] = o["diffuse"]
        mat.update(o)
        p = actor.GetProperty()
        p.SetInterpolation({"flat": vtk.VTK_FLAT, "gouraud": vtk.VTK_GOURAUD,
                            "phong": vtk.VTK_PHONG}[m.get("shading", "phong")])
        p.SetAmbient(1.0)
        p.SetAmbientColor(*(i_a * np.array(mat["ambient"], dtype=np.float64)))
        p.SetDiffuse(1.0)
        p.SetDiffuseColor(*mat["diffuse"])
        p.SetSpecular(1.0)
        p.SetSpecularColor(*mat["specular"])
        p.SetSpecularPower(float(mat["shininess"]))
        p.SetBackfaceCulling(bool(sc.get("cull_back_faces", False)))
        actor.GetMapper().ScalarVisibilityOff()

    for li in lights:
        lt = vtk.vtkLight()
        lt.SetLightTypeToSceneLight()
        inten = np.array(li.get("intensity", [1, 1, 1]), dtype=np.float64)
        peak = float(inten.max())
        lt.SetIntensity(peak)
        lt.SetColor(*(inten / peak if peak > 0 else inten))
        if li["kind"] == "point":
            lt.SetPositional(True)
            lt.SetPosition(*li["position"])
            lt.SetFocalPoint(*(np.array(li["position"]) - [0, 0, 1]))
            lt.SetConeAngle(180.0)
            lt.SetAttenuationValues(*li.get("attenuation", [1, 0, 0]))
        else:
            lt.SetPositional(False)
            lt.SetPosition(*(-np.array(li["direction"], dtype=np.float64)))
            lt.SetFocalPoint(0, 0, 0)
        ren.AddLight(lt)

    c = sc["camera"]
    cam = ren.GetActiveCamera()
    cam.SetPosition(*c["eye"])
    cam.SetFocalPoint(*c["target"])
    cam.SetViewUp(*c.get("up", [0, 1, 0]))
    cam.SetViewAngle(float(c.get("fov_y", 40)))
    cam.SetUseHorizontalViewAngle(False)
    if "near" not in c or "far" not in c:
        die("the scene's [camera] needs near and far")
    pl.camera_set = True  # keep PyVista from resetting the camera in show()
    want = (tuple(c["eye"]), tuple(c["target"]), tuple(c.get("up", [0, 1, 0])))
    return pl, cam, want, (float(c["near"]), float(c["far"])), w, h, triangles


def render(pl, cam, clip):
    cam.SetClippingRange(*clip)  # after anything that may have reset it
    pl.ren_win.Render()
    pl.ren_win.WaitForCompletion()


def main():
    ap = argparse.ArgumentParser(description="Render a tileshade scene with PyVista/VTK")
    ap.add_argument("scene")
    ap.add_argument("--frames", type=int, default=10, help="timed frames after the warm-up")
    ap.add_argument("--out", help="PNG of the first frame")
    ap.add_argument("--json", help="write the timings here")
    ap.add_argument("--size", help="WxH, overrides [image]")
    args = ap.parse_args()

    pl, cam, want, clip, w, h, triangles = setup(args.scene, args)
    pl.show(auto_close=False)  # creates the window (one render)
    render(pl, cam, clip)  # the warm-up frame with our clipping range
    rgb = pl.screenshot(return_img=True)
    process_s = process_age_s()
    got = (cam.GetPosition(), cam.GetFocalPoint())
    if not (np.allclose(got[0], want[0]) and np.allclose(got[1], want[1])
            and np.allclose(cam.GetClippingRange(), clip)):
        die(f"VTK's camera moved: {got}, {cam.GetClippingRange()} (wanted {want}, {clip})")

    frames_ms = []
    for _ in range(args.frames):
        t = time.perf_counter()
        render(pl, cam, clip)
        frames_ms.append((time.perf_counter() - t) * 1e3)

    if args.out:
        from PIL import Image
        Image.fromarray(np.ascontiguousarray(rgb[:, :, :3])).save(args.out)
    caps = pl.ren_win.ReportCapabilities()
    gl = {k: v.strip() for k, v in (ln.split(":", 1) for ln in caps.splitlines()
                                    if ln.startswith("OpenGL ") and ":" in ln)}
    res = {
        "peer": "pyvista",
        "pyvista_version": pv.__version__,
        "vtk_version": vtk.vtkVersion.GetVTKVersion(),
        "gl_renderer": gl.get("OpenGL renderer string"),
        "gl_version": gl.get("OpenGL version string"),
        "scene": args.scene,
        "frames_ms": [round(x, 3) for x in frames_ms],
        "median_ms": round(statistics.median(frames_ms), 3) if frames_ms else None,
        "min_ms": round(min(frames_ms), 3) if frames_ms else None,
        "process_s": round(process_s, 3),
        "width": w,
        "height": h,
        "triangles": triangles,
    }
    pl.close()
    text = json.dumps(res, indent=1)
    if args.json:
        with open(args.json, "w") as f:
            f.write(text + "\n")
    print(text)


if __name__ == "__main__":
    main()
