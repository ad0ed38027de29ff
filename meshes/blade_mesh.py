#!/usr/bin/python3
"""The blade of case D (docs/cases.md D): a steel plate 0.05 m thick, inclined 60 degrees to the
horizontal, its bottom and top cut horizontally (a parallelogram). The front-bottom corner (the
cutting tip) is at TIP; the plate leans back (away from the soil, which lies at x > TIP x).

Structured: ACROSS cells over the horizontal width 0.05 / sin 60 and ALONG cells up the plate, each
parallelogram cell split along its shorter diagonal, all triangles counter-clockwise.
3 x 62 cells give 372 triangles (the paper's mesh has 375).

    /usr/bin/python3 meshes/blade_mesh.py meshes/blade.vtu
"""
import math
import sys

import vtk

THICKNESS = 0.05           # m, measured normal to the plate
ANGLE = math.radians(60)   # to the horizontal
TIP = (-0.011, 0.51)       # front-bottom corner: 1 mm left of the soil's left face (x = -0.01), depth 0.5 m
HEIGHT = 0.8               # vertical extent: the top stands 0.3 m above the soil surface (y = 1.01)
ACROSS, ALONG = 3, 62

width = THICKNESS / math.sin(ANGLE)                       # horizontal width of the plate
along = (-HEIGHT / math.tan(ANGLE), HEIGHT)               # front-bottom to front-top
pts = vtk.vtkPoints()
for j in range(ALONG + 1):
    for i in range(ACROSS + 1):
        s, a = j / ALONG, i / ACROSS
        pts.InsertNextPoint(TIP[0] - a * width + s * along[0], TIP[1] + s * along[1], 0.0)

def node(i, j):
    return j * (ACROSS + 1) + i

cells = vtk.vtkCellArray()
for j in range(ALONG):
    for i in range(ACROSS):
        # i runs from the front face back (-x): corners p00, p10 (back), p11, p01 (up).
        p00, p10, p11, p01 = node(i, j), node(i + 1, j), node(i + 1, j + 1), node(i, j + 1)
        # The diagonal p10-p01 is the shorter one (the cell's angle at p00 is 60 degrees).
        for tri in ((p00, p01, p10), (p10, p01, p11)):
            t = vtk.vtkTriangle()
            for k, n in enumerate(tri):
                t.GetPointIds().SetId(k, n)
            cells.InsertNextCell(t)

grid = vtk.vtkUnstructuredGrid()
grid.SetPoints(pts)
grid.SetCells(vtk.VTK_TRIANGLE, cells)
w = vtk.vtkXMLUnstructuredGridWriter()
w.SetFileName(sys.argv[1] if len(sys.argv) > 1 else "blade.vtu")
w.SetInputData(grid)
w.SetDataModeToAscii()
w.Write()
print(f"{grid.GetNumberOfPoints()} nodes, {grid.GetNumberOfCells()} triangles")
