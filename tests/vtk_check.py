#!/usr/bin/env python3
"""Opens csh-dem's VTK frames with VTK itself: two .pvd series of the same run, one ASCII, one
binary (appended, base64, zlib).

usage: vtk_check.py ASCII.pvd BINARY.pvd --points N --frames K --arrays a,b,...

Every frame listed in each .pvd must load with vtkXMLPolyDataReader, have N points and N vertex
cells, and carry each named array (plus the Points); the two series must list the same times
and hold the same numbers bit for bit (the ASCII doubles are shortest round-trip). Prints what
it found; exits 1 on any mismatch.
"""
import argparse
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader


def series(pvd):
    """(time, polydata) of every frame of a .pvd collection."""
    out = []
    for ds in ET.parse(pvd).getroot().findall("./Collection/DataSet"):
        r = vtkXMLPolyDataReader()
        r.SetFileName(os.path.join(os.path.dirname(pvd), ds.get("file")))
        r.Update()
        if r.GetErrorCode() != 0:
            raise SystemExit(f"VTK could not read {ds.get('file')}: error {r.GetErrorCode()}")
        out.append((float(ds.get("timestep")), r.GetOutput()))
    return out


def arrays(poly, names):
    pd = poly.GetPointData()
    got = {}
    for name in names:
        a = pd.GetArray(name)
        got[name] = None if a is None else vtk_to_numpy(a)
    got["Points"] = vtk_to_numpy(poly.GetPoints().GetData())
    return got


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("ascii")
    ap.add_argument("binary")
    ap.add_argument("--points", type=int, required=True)
    ap.add_argument("--frames", type=int, required=True)
    ap.add_argument("--arrays", required=True)
    args = ap.parse_args()
    names = args.arrays.split(",")
    errors = []
    a, b = series(args.ascii), series(args.binary)
    print(f"vtk: {len(a)} ascii frames, {len(b)} binary frames")
    if len(a) != args.frames or len(b) != args.frames:
        errors.append(f"frames {len(a)}/{len(b)}, expected {args.frames}")
    for k, ((ta, pa), (tb, pb)) in enumerate(zip(a, b)):
        if ta != tb:
            errors.append(f"frame {k}: times {ta} != {tb}")
        for which, p in (("ascii", pa), ("binary", pb)):
            if p.GetNumberOfPoints() != args.points or p.GetNumberOfVerts() != args.points:
                errors.append(
                    f"frame {k} {which}: {p.GetNumberOfPoints()} points, "
                    f"{p.GetNumberOfVerts()} verts, expected {args.points}"
                )
        xa, xb = arrays(pa, names), arrays(pb, names)
        for name in names + ["Points"]:
            if xa[name] is None or xb[name] is None:
                errors.append(f"frame {k}: array {name} missing")
                continue
            if xa[name].shape[0] != args.points or not np.array_equal(xa[name], xb[name]):
                errors.append(f"frame {k}: array {name} differs between ascii and binary")
        print(f"  frame {k} t={ta}: {len(names) + 1} arrays, ascii == binary")
    for e in errors:
        print("ERROR:", e)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
