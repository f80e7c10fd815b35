#!/usr/bin/python3
"""Usage: xdmf_readback.py BDEM SOURCE_DIR WORK_DIR

result.xdmf read by a reader that is not bdem's (meshio's XDMF readers): a static UCS, a 3D DLSM
UCS (static and explicit), a small rock-cutting run (breakable bonds, a moving cutter) and a `bdem compare` punch. Every
array of every grid (particles, bonds, walls, FEM) and every frame comes out of meshio equal to
the dataset in result.h5 (h5py) it names, and the arrays hold what the run says: bond normal
forces are kn times the pair's elongation, the broken flags add up to summary.json's broken
count, the fragment ids split the particles along the broken bonds into fragments.csv's count,
the cutter moves at its velocity, the FEM mesh is summary.json's. Then the output folder is moved
and read again.

meshio 7 reads one grid per document (meshio.read: a Uniform grid; TimeSeriesReader: one Temporal
collection), where ParaView reads result.xdmf's Domain of several grids as one multiblock. So each
grid of the Domain is handed to meshio as a document of its own, unchanged, next to result.xdmf
(HDF references are relative to the document's folder); for the geometry of frame k > 0, whose
particles' Topology is an XInclude of frame 0's, that frame's grid goes alone with the included
element in place of the include and without its Time (meshio's TimeSeriesReader ignores later
frames' geometry, meshio.read refuses a Time)."""
import copy
import csv
import json
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np

try:
    import meshio
except ImportError:
    print("SKIP: xdmf_readback needs meshio (Debian python3-meshio; scripts/setup installs it)")
    sys.exit(77)

BDEM, SRC, WORK = sys.argv[1:4]
XI = "{http://www.w3.org/2001/XInclude}include"
failures = []
checks = 0


def check(ok, what):
    global checks
    checks += 1
    if not ok:
        failures.append(what)
        print("FAIL: " + what)


def same(a, b, what):
    a, b = np.asarray(a), np.asarray(b)
    check(a.shape == b.shape and np.array_equal(a, b), what + " (meshio %s vs h5py %s)" % (a.shape, b.shape))


def run(name, command, case, *sets, every=None):
    out = os.path.join(WORK, name)
    args = [BDEM, command, os.path.join(SRC, "cases", case), "--out", out]
    if command == "explicit":
        args.append("--quiet")
    if every:
        args += ["--every", str(every)]
    for s in sets:
        args += ["--set", s]
    r = subprocess.run(args, capture_output=True, text=True)
    if r.returncode != 0:
        print(r.stdout + r.stderr)
        sys.exit("FAIL: %s exited %d" % (" ".join(args), r.returncode))
    return out


def grids(folder):
    """The Domain's grids of folder/result.xdmf by name, each also written as a document alone."""
    tree = ET.parse(os.path.join(folder, "result.xdmf"))
    domain = tree.getroot().find("Domain")
    found = {}
    for grid in domain.findall("Grid"):
        name = grid.get("Name")
        path = os.path.join(folder, ".readback_%s.xdmf" % name)
        write_alone(grid, path)
        found[name] = (grid, path)
    return found


def write_alone(grid, path):
    root = ET.Element("Xdmf", Version="3.0")
    ET.SubElement(root, "Domain").append(grid)
    ET.ElementTree(root).write(path, xml_declaration=True, encoding="UTF-8")


def h5(f, item):
    """The dataset a DataItem names (result.h5:/path)."""
    file_name, path = item.text.strip().split(":")
    check(file_name == "result.h5", "a bare, relative file name: " + item.text.strip())
    return f[path][()]


def attributes(grid, f):
    """name -> (center, values from h5py) of a Uniform grid's attributes (HDF or inline XML)."""
    out = {}
    for a in grid.findall("Attribute"):
        item = a.find("DataItem")
        if item.get("Format") == "HDF":
            values = h5(f, item)
        else:
            values = np.array(item.text.split(), dtype=np.int64)
        out[a.get("Name")] = (a.get("Center"), values)
    return out


def compare_mesh(mesh, grid, f, what):
    """Points, cells and every attribute meshio read from a Uniform grid, against h5py."""
    same(mesh.points, h5(f, grid.find("Geometry/DataItem")), what + " points")
    topo = grid.find("Topology/DataItem")
    if topo is not None and topo.get("Format") == "HDF":
        same(mesh.cells[0].data, h5(f, topo), what + " cells")
    for name, (center, values) in attributes(grid, f).items():
        got = mesh.point_data[name] if center == "Node" else mesh.cell_data[name][0]
        same(got, values, "%s %s" % (what, name))


def read_static(folder, expected):
    """Every static grid through meshio.read; returns them by name with result.h5 open."""
    f = h5py.File(os.path.join(folder, "result.h5"), "r")
    found = grids(folder)
    check(sorted(found) == sorted(expected), "%s: grids %s, expected %s" % (folder, sorted(found), sorted(expected)))
    meshes = {}
    for name, (grid, path) in found.items():
        meshes[name] = meshio.read(path)
        compare_mesh(meshes[name], grid, f, "%s %s" % (os.path.basename(folder), name))
    return f, meshes


def read_frames(folder, expected):
    """Every frame of every temporal collection, attributes through meshio's TimeSeriesReader and
    geometry through meshio.read of the frame alone. Returns {grid: [mesh per frame]}."""
    f = h5py.File(os.path.join(folder, "result.h5"), "r")
    found = grids(folder)
    check(sorted(found) == sorted(expected), "%s: collections %s, expected %s" % (folder, sorted(found), sorted(expected)))
    frames = {}
    for name, (collection, path) in found.items():
        uniforms = collection.findall("Grid")
        with meshio.xdmf.TimeSeriesReader(path) as series:
            series.read_points_cells()
            check(series.num_steps == len(f["frames/time"]), "%s: %d frames" % (name, series.num_steps))
            times = []
            for k in range(series.num_steps):
                t, point_data, cell_data = series.read_data(k)
                times.append(t)
                for attr, (center, values) in attributes(uniforms[k], f).items():
                    got = point_data[attr] if center == "Node" else cell_data[attr][0]
                    same(got, values, "%s frame %d %s" % (name, k, attr))
            same(np.array(times), f["frames/time"][()], name + " times")
        first_topology = uniforms[0].find("Topology")
        frames[name] = []
        for k, grid in enumerate(uniforms):
            alone = copy.deepcopy(grid)
            include = alone.find(XI)
            if include is not None:  # XInclude of frame 0's Topology (element(/1/1/1/1/2))
                check(include.get("xpointer") == "element(/1/1/1/1/2)", "the include names frame 0's Topology")
                alone.insert(list(alone).index(include), copy.deepcopy(first_topology))
                alone.remove(include)
            alone.remove(alone.find("Time"))  # meshio.read takes no Time in a Uniform grid
            frame_path = os.path.join(folder, ".readback_%s_%d.xdmf" % (name, k))
            write_alone(alone, frame_path)
            mesh = meshio.read(frame_path)
            compare_mesh(mesh, alone, f, "%s frame %d" % (name, k))
            frames[name].append(mesh)
    return f, frames


def bond_elongation(points, u, pairs):
    d = points[pairs[:, 1]] - points[pairs[:, 0]]
    n = d / np.linalg.norm(d, axis=1)[:, None]
    return np.einsum("ij,ij->i", u[pairs[:, 1]] - u[pairs[:, 0]], n)


def static_ucs():
    out = run("static", "static", "ucs_t20.toml", "packing.N=30", "bonds.ks_ratio=0.2")
    f, g = read_static(out, ["particles", "bonds", "walls"])
    p, b = g["particles"], g["bonds"]
    kn = f.attrs["kn"]
    pos = np.pad(p.points, ((0, 0), (0, 3 - p.points.shape[1])))
    stretch = bond_elongation(pos, p.point_data["displacement"], b.cells[0].data)
    fn = b.cell_data["normal_force"][0]
    check(np.max(np.abs(fn - kn * stretch)) <= 1e-9 * np.max(np.abs(fn)), "static: normal force = kn elongation")
    check(np.max(np.abs(fn)) > 0, "static: bonds carry force")
    same(p.point_data["rotation"], f["solution/displacement"][:, 2], "static rotation = theta column")
    # The top platen is drawn at the specimen's top (radii included) and moves by the prescribed uy.
    walls = g["walls"]
    top = np.argmax(walls.points[:, 1])
    y_top = np.max(pos[:, 1] + f["particles/radius"][()])
    check(abs(walls.points[top, 1] - y_top) <= 1e-9 * y_top, "static: top wall at the specimen's top")
    summary = json.load(open(os.path.join(out, "summary.json")))
    check(walls.point_data["displacement"][top, 1] < 0, "static: the top wall moves down")
    print("static UCS: %d particles, %d bonds, kn %g, walls %d" % (len(pos), len(fn), kn, len(walls.cells[0].data)))
    return out, summary


def dlsm_ucs():
    out = run("dlsm", "static", "dlsm_ucs.toml")
    f, g = read_static(out, ["particles", "bonds", "walls"])
    p, b = g["particles"], g["bonds"]
    check(p.points.shape[1] == 3, "3D: XYZ geometry")
    check("rotation" not in p.point_data and "moment" not in b.cell_data, "3D points: no rotation, no moment")
    check(np.all(b.cell_data["shear_force"][0] >= 0), "DLSM: shear force is a magnitude")
    check(b.cells[0].type == "line" and g["walls"].cells[0].type == "quad", "3D: bonds lines, walls quads")
    same(b.cell_data["normal_force"][0], f["solution/bond_force"][:, 0], "DLSM normal force = bond_force column 0")
    print("3D DLSM UCS: %d points, %d bonds" % (len(p.points), len(b.cells[0].data)))


def dlsm_explicit():
    """The 3D UCS explicitly: frames of points (ux, uy, uz) between moving platens (quads)."""
    out = run("dlsm_explicit", "explicit", "dlsm_ucs.toml", every=500)
    f, frames = read_frames(out, ["particles", "bonds", "walls"])
    last = len(frames["particles"]) - 1
    p, w = frames["particles"][last], frames["walls"][last]
    same(p.points, f["particles/position"][()] + f["frames/%d/displacement" % last][()],
         "3D frame: geometry = reference + (ux, uy, uz)")
    same(p.point_data["velocity"], f["frames/%d/velocity" % last][()], "3D velocity = (vx, vy, vz)")
    check("rotation" not in p.point_data and "angular_velocity" not in p.point_data, "3D points: no rotation")
    check(w.cells[0].type == "quad" and len(w.cells[0].data) == 2, "3D: two platens as quads")
    top = int(np.argmax(w.points[:, 1]))
    check(w.point_data["displacement"][top, 1] < 0, "3D: the top platen has moved down")
    print("3D DLSM explicit: %d frames, top platen uy %.6g m" % (last + 1, w.point_data["displacement"][top, 1]))


def cutting():
    out = run("cutting", "explicit", "cutting_ks02.toml", "packing.width=120", "packing.height=60",
              "test.cut_depth=10", "test.cut_length=20", every=3000)
    f, frames = read_frames(out, ["particles", "bonds", "walls"])
    summary = json.load(open(os.path.join(out, "summary.json")))
    last_p, last_b, last_w = frames["particles"][-1], frames["bonds"][-1], frames["walls"][-1]
    broken = last_b.cell_data["broken"][0]
    check(int(np.count_nonzero(broken)) == summary["broken_bonds"] > 0,
          "cutting: %d broken flags, summary.json %s" % (np.count_nonzero(broken), summary["broken_bonds"]))
    # Fragments: connected components of the intact bonds, as many as fragments.csv has rows.
    fragment = last_p.point_data["fragment"]
    pairs = last_b.cells[0].data
    intact = pairs[broken == 0]
    check(np.all(fragment[intact[:, 0]] == fragment[intact[:, 1]]), "cutting: intact bonds join one fragment")
    parent = list(range(len(fragment)))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for i, j in intact:
        parent[find(i)] = find(j)
    components = len({find(i) for i in range(len(fragment))})
    rows = sum(1 for _ in csv.reader(open(os.path.join(out, "fragments.csv")))) - 1
    check(len(np.unique(fragment)) == components == rows == summary["fragments"]["count"],
          "cutting: %d fragment ids, %d components, %d fragments.csv rows" % (len(np.unique(fragment)), components, rows))
    # Current positions: reference + displacement, and the bonds drawn on them.
    ref = np.pad(f["particles/position"][()], ((0, 0), (0, 1)))
    same(last_p.points, ref + last_p.point_data["displacement"], "cutting: geometry = reference + displacement")
    same(last_b.points, last_p.points, "cutting: bonds on the particles' current points")
    # The cutter: a segment wall moving at its velocity (the case's), displaced by v t.
    t = f["frames/time"][-1]
    moved = last_w.point_data["displacement"]
    speed = np.linalg.norm(moved[-1]) / t
    check(abs(speed - 3.0) <= 1e-9 * 3.0, "cutting: the cutter at test.cutter_speed = 3 m/s")
    check( np.allclose(last_w.points - frames["walls"][0].points, moved, rtol=0, atol=1e-12 * np.max(np.abs(last_w.points))),
          "cutting: walls moved by their displacement")
    vel = last_p.point_data["velocity"]
    check(np.all(vel[:, 2] == 0) and "angular_velocity" in last_p.point_data, "cutting: velocity (vx, vy, 0), omega apart")
    same(last_p.point_data["angular_velocity"], f["frames/%d/velocity" % (len(frames["particles"]) - 1)][:, 2], "omega column")
    print("cutting: %d frames, %d broken bonds, %d fragments, cutter speed %.6g m/s" % (len(frames["particles"]), np.count_nonzero(broken), rows, speed))


def compare():
    out = run("compare", "compare", "punch_t100.toml")
    f, g = read_static(out, ["particles", "bonds", "walls", "fem"])
    summary = json.load(open(os.path.join(out, "summary.json")))
    fem = g["fem"]
    check(len(fem.points) == summary["fem"]["nodes"], "compare: FEM nodes")
    nx, ny = summary["fem"]["elements"]
    check(len(fem.cells[0].data) == nx * ny, "compare: FEM elements")
    uy = fem.point_data["displacement"][:, 1]
    dem_uy = g["particles"].point_data["displacement"][:, 1]
    # The same punch: the two fields' largest settlements agree (the FEM is the DEM's reference).
    check(abs(uy.min() - dem_uy.min()) <= 0.2 * abs(dem_uy.min()),
          "compare: FEM min uy %g vs DEM %g" % (uy.min(), dem_uy.min()))
    print("compare: FEM %d nodes, %d %s elements; min uy FEM %.6g, DEM %.6g" % (len(fem.points), nx * ny, fem.cells[0].type, uy.min(), dem_uy.min()))


def moved(out):
    """The static run's folder moved elsewhere still reads, every array the same."""
    before = {k: m.point_data["displacement"] for k, m in read_static(out, ["particles", "bonds", "walls"])[1].items()}
    target = os.path.join(WORK, "moved", "elsewhere")
    os.makedirs(os.path.dirname(target), exist_ok=True)
    shutil.move(out, target)
    check(not os.path.exists(out), "the old folder is gone")
    f, g = read_static(target, ["particles", "bonds", "walls"])
    for name, u in before.items():
        same(g[name].point_data["displacement"], u, "moved: " + name)
    print("moved folder: read again from " + target)


shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
static_out, _ = static_ucs()
dlsm_ucs()
dlsm_explicit()
cutting()
compare()
moved(static_out)
print("%d checks, %d failures" % (checks, len(failures)))
sys.exit(1 if failures else 0)
