#!/usr/bin/env pvpython
"""Picture of a bdem run in ParaView (docs/output.md): opens result.xdmf, draws the disks as
circles sized by their radius and coloured by displacement, the bonds coloured by their normal
force, the broken bonds black, the walls (platens, cutter) grey and, for `bdem compare`, the FEM
mesh as a wireframe, then saves a PNG.

Usage: pvpython scripts/paraview_view.py RUN [--png FILE] [--time last|first|T] [--size W H]
                                            [--bond-array normal_force|shear_force|moment]
  RUN      an output folder (its result.xdmf) or a result.xdmf
  --png    the picture to write (default RUN/view.png)
  --time   which frame of an explicit run (default the last)
Runs with `pvpython` or `pvbatch` (Debian's ParaView renders through X: without a display, under
`xvfb-run -a`). Exit 0 when the PNG is
written; 2 for a bad argument or a file without the particles' grid."""
import argparse
import os
import shutil
import sys
import tempfile
import xml.etree.ElementTree as ET

from paraview import simple as pv


def fail(message):
    print("paraview_view.py: " + message, file=sys.stderr)
    sys.exit(2)


def parse():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("run")
    p.add_argument("--png")
    p.add_argument("--time", default="last")
    p.add_argument("--size", nargs=2, type=int, default=[1200, 900])
    p.add_argument("--bond-array", default="normal_force")
    a = p.parse_args()
    xdmf = os.path.join(a.run, "result.xdmf") if os.path.isdir(a.run) else a.run
    if not os.path.isfile(xdmf):
        fail("no result.xdmf at " + a.run)
    folder = os.path.dirname(os.path.abspath(xdmf))
    return a, xdmf, a.png or os.path.join(folder, "view.png")


def open_grids(xdmf, scratch):
    """One reader per grid of result.xdmf (particles, bonds, walls, fem), by name. ParaView's XDMF 3
    readers give a Domain of several grids as unnamed pieces or blocks, so each grid is read from a
    document of its own in `scratch` whose HDF references name result.h5 by its full path."""
    ET.register_namespace("xi", "http://www.w3.org/2001/XInclude")
    tree = ET.parse(xdmf)
    domain = tree.getroot().find("Domain")
    h5 = os.path.join(os.path.dirname(os.path.abspath(xdmf)), "")
    readers = {}
    for grid in domain.findall("Grid") if domain is not None else []:
        for item in grid.iter("DataItem"):
            if item.get("Format") == "HDF":
                item.text = h5 + item.text.strip()
        root = ET.Element("Xdmf", Version="3.0")
        ET.SubElement(root, "Domain").append(grid)
        name = grid.get("Name")
        path = os.path.join(scratch, name + ".xdmf")
        ET.ElementTree(root).write(path, xml_declaration=True, encoding="UTF-8")
        readers[name] = pv.Xdmf3ReaderS(registrationName=name, FileName=[path])
    return readers


def colour(display, view, location, array, preset):
    pv.ColorBy(display, (location, array))
    lut = pv.GetColorTransferFunction(array)
    lut.ApplyPreset(preset, True)
    display.RescaleTransferFunctionToDataRange(False, True)
    display.SetScalarBarVisibility(view, True)
    bar = pv.GetScalarBar(lut, view)
    bar.Title = array
    bar.ComponentTitle = "magnitude" if array in ("displacement", "velocity") else ""
    bar.TitleColor = bar.LabelColor = [0, 0, 0]  # on the white background
    return lut


def main():
    a, xdmf, png = parse()
    scratch = tempfile.mkdtemp(prefix="paraview_view_")
    grids = open_grids(xdmf, scratch)
    if "particles" not in grids:
        fail(xdmf + " has no particles grid (grids: %s)" % ", ".join(grids))
    times = list(grids["particles"].TimestepValues or [])
    view = pv.GetActiveViewOrCreate("RenderView")
    view.ViewSize = a.size
    view.Background = [1, 1, 1]
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0
    view.OrientationAxesVisibility = 0
    if times:
        t = {"last": times[-1], "first": times[0]}.get(a.time)
        view.ViewTime = t if t is not None else float(a.time)
    particles = grids["particles"]
    particles.UpdatePipeline(view.ViewTime)
    bounds = particles.GetDataInformation().GetBounds()
    three_d = bounds[5] > bounds[4]
    rmax = particles.PointData["radius"].GetRange()[1] if particles.PointData["radius"] else 0

    def in_front(source):
        """2D: lifted above the disks' spheres, so the disks do not hide the bonds and walls."""
        if three_d:
            return source
        lifted = pv.Transform(Input=source)
        lifted.Transform.Translate = [0, 0, 1.01 * rmax]
        return lifted
    # A sphere of 32 sides seen along z is the disk (the 2D glyph's circle has 8); unit diameter.
    glyph = pv.Glyph(registrationName="disks", Input=particles, GlyphType="Sphere")
    glyph.GlyphType.ThetaResolution = 32
    glyph.GlyphType.PhiResolution = 16
    glyph.ScaleArray = ["POINTS", "radius"]
    glyph.ScaleFactor = 2.0  # a unit glyph is one across: twice the radius is the diameter
    glyph.OrientationArray = ["POINTS", "No orientation array"]
    glyph.GlyphMode = "All Points"
    disks = pv.Show(glyph, view)
    colour(disks, view, "POINTS", "displacement", "Viridis (matplotlib)")

    if "fem" in grids:
        fem = pv.Show(grids["fem"], view)
        fem.SetRepresentationType("Wireframe")
        fem.AmbientColor = fem.DiffuseColor = [0.4, 0.4, 0.4]
        fem.Opacity = 0.5

    if "bonds" in grids:
        bonds = grids["bonds"]
        bonds.UpdatePipeline(view.ViewTime)
        shown = bonds
        broken = bonds.CellData["broken"] is not None
        if broken:
            # Intact bonds coloured by force, the broken ones black and thicker: the cracks.
            intact = pv.Threshold(registrationName="intact", Input=bonds)
            intact.Scalars = ["CELLS", "broken"]
            intact.LowerThreshold, intact.UpperThreshold = 0, 0
            cracks = pv.Threshold(registrationName="cracks", Input=bonds)
            cracks.Scalars = ["CELLS", "broken"]
            cracks.LowerThreshold, cracks.UpperThreshold = 1, 127
            crack_display = pv.Show(in_front(cracks), view)
            crack_display.ColorArrayName = ["POINTS", ""]
            crack_display.AmbientColor = crack_display.DiffuseColor = [0, 0, 0]
            crack_display.LineWidth = 3
            shown = intact
        bond_display = pv.Show(in_front(shown), view)
        colour(bond_display, view, "CELLS", a.bond_array, "Cool to Warm")
        bond_display.LineWidth = 2

    if "walls" in grids:
        walls = pv.Show(in_front(grids["walls"]), view)
        walls.ColorArrayName = ["POINTS", ""]
        walls.AmbientColor = walls.DiffuseColor = [0.45, 0.45, 0.45]
        walls.LineWidth = 4
        walls.Opacity = 0.35 if three_d else 1  # 3D platens are quads: see through them

    # Looking down z at the particles' centre (3D: from an oblique corner), then fitted to all.
    centre = [(bounds[0] + bounds[1]) / 2, (bounds[2] + bounds[3]) / 2, (bounds[4] + bounds[5]) / 2]
    view.CameraFocalPoint = centre
    direction = [1.2, 0.8, 1.6] if three_d else [0, 0, 1]  # y (the loading axis) up
    view.CameraPosition = [c + d for c, d in zip(centre, direction)]
    view.CameraViewUp = [0, 1, 0]
    view.CameraParallelProjection = 0 if three_d else 1
    if not three_d:
        view.InteractionMode = "2D"
    pv.Render(view)
    view.ResetCamera(False)
    pv.Render(view)
    pv.SaveScreenshot(png, view, ImageResolution=a.size)
    print("paraview_view.py: wrote %s (grids %s%s)" % (
        png, ", ".join(grids), ", time %g" % view.ViewTime if times else ""))
    shutil.rmtree(scratch, ignore_errors=True)


main()
