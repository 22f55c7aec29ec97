"""Particle snapshots for ParaView: binary VTU files written through meshio, and a PVD
collection that lists them with their times so that ParaView opens the run as one animation.

Each particle is a vertex cell; point data are velocity (and vorticity when given) as
3-vectors, density, pressure, kind (0 fluid, 1 wall, 2 moving body) and the stable id. Every
file is written atomically (wecpipe.io.atomic_path).

References
----------
VTK file formats (XML VTKUnstructuredGrid, ParaView Data collection), Kitware.
meshio, N. Schloemer et al., https://github.com/nschloe/meshio.
"""
from __future__ import annotations

from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

from . import atomic_path


def write_vtu(path, arrays, vorticity=None):
    """Write the particles of `arrays` (a Simulation.arrays() dict) to the binary VTU file `path`."""
    import meshio
    points = np.column_stack([arrays["x"], arrays["y"], arrays["z"]]).astype(float)
    n = len(points)
    data = {"velocity": np.column_stack([arrays["vx"], arrays["vy"], arrays["vz"]]).astype(float),
            "rho": np.asarray(arrays["rho"], float), "pressure": np.asarray(arrays["pressure"], float),
            "kind": np.asarray(arrays["kind"], np.int32), "id": np.asarray(arrays["id"], np.int64)}
    if vorticity is not None:
        data["vorticity"] = np.asarray(vorticity, float).reshape(n, 3)
    mesh = meshio.Mesh(points, [("vertex", np.arange(n).reshape(-1, 1))], point_data=data)
    with atomic_path(path) as tmp:
        meshio.write(tmp, mesh, file_format="vtu", binary=True)
    return Path(path)


def write_pvd(path, entries):
    """Write the ParaView collection `path` of (time, file) entries; files relative to its folder."""
    path = Path(path)
    lines = ['<?xml version="1.0"?>',
             '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">', "  <Collection>"]
    for t, f in entries:
        rel = Path(f).resolve().relative_to(path.parent.resolve()).as_posix()
        lines.append(f'    <DataSet timestep="{float(t):.9g}" part="0" file={quoteattr(rel)}/>')
    lines += ["  </Collection>", "</VTKFile>", ""]
    with atomic_path(path) as tmp:
        tmp.write_text("\n".join(lines))
    return path


def read_pvd(path):
    """The (time, file) entries of a PVD collection written by write_pvd (absolute paths)."""
    import xml.etree.ElementTree as ET
    path = Path(path)
    root = ET.parse(path).getroot()
    return [(float(d.get("timestep")), path.parent / d.get("file")) for d in root.iter("DataSet")]
