#!/usr/bin/env python3
"""Reads a `wetsim export` folder back with the real tools and compares it with run.h5.

    export_check.py RUN_DIR EXPORT_DIR FRAMES

FRAMES: the run.h5 frame indices the export holds, comma-separated. Each reader must import and
read its file, or the check fails (nothing is skipped):
  - ASE (ase.io.read) on packing.xyz: positions, velocities, radii, disk ids, species, the cell,
    pbc, time and step, exactly (17 significant digits round-trip a double);
  - MDAnalysis (LAMMPSDUMP) on packing.dump: positions, velocities, box, ids and types, to
    MDAnalysis's float32;
  - VTK (vtkXMLUnstructuredGridReader) on each .vtu the .pvd lists: points, radius, velocity,
    species, disk id, time, and the bridge line cells against run.h5's bridge pairs, exactly;
  - series.csv against run.h5's time series, exactly.
Prints one line per reader; exits 1 at the first difference.
"""
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np

run_dir, export_dir, frames_arg = sys.argv[1:4]
frames = [int(i) for i in frames_arg.split(",")]


def fail(what):
    print(f"export_check: {what}")
    sys.exit(1)


def same(name, got, want, rtol=0.0, atol=0.0):
    got, want = np.asarray(got), np.asarray(want)
    if got.shape != want.shape:
        fail(f"{name}: shape {got.shape}, run.h5 {want.shape}")
    if rtol == 0 and atol == 0:
        if not np.array_equal(got, want):
            k = np.argwhere(got != want)[0]
            fail(f"{name}: differs at {tuple(k)}: {got[tuple(k)]!r} against {want[tuple(k)]!r}")
    elif not np.allclose(got, want, rtol=rtol, atol=atol):
        fail(f"{name}: differs beyond rtol {rtol}, atol {atol}")


h5 = h5py.File(f"{run_dir}/run.h5", "r")
P = "particles/all/"
L = h5[P + "box/edges"][0]
radius, species, ids = h5[P + "radius"][:], h5[P + "species"][:], h5[P + "id"][:]
pos = h5[P + "position/value"]
vel = h5[P + "velocity/value"]
times, steps = h5[P + "position/time"][:], h5[P + "position/step"][:]
offset, pairs = h5["connectivity/bridges/offset"][:], h5["connectivity/bridges/value"][:]
n = len(radius)
thickness = 2 * radius.max()
names = np.array(["small" if s == 0 else "large" for s in species])

# ASE on the extended XYZ.
import ase.io

atoms = ase.io.read(f"{export_dir}/packing.xyz", index=":", format="extxyz")
if len(atoms) != len(frames):
    fail(f"ASE: {len(atoms)} frames, expected {len(frames)}")
for a, i in zip(atoms, frames):
    same(f"ASE frame {i} positions", a.positions[:, :2], pos[i])
    same(f"ASE frame {i} z", a.positions[:, 2], np.zeros(n))
    same(f"ASE frame {i} velocities", a.arrays["velo"][:, :2], vel[i])
    same(f"ASE frame {i} radius", a.arrays["radius"], radius[ids])
    same(f"ASE frame {i} disk_id", a.arrays["disk_id"], ids)
    same(f"ASE frame {i} symbols", np.array(a.get_chemical_symbols()),
         np.where(species[ids] == 0, "H", "He"))
    same(f"ASE frame {i} disk_type", a.arrays["disk_type"], names[ids])
    same(f"ASE frame {i} cell", np.asarray(a.cell), np.diag([L, L, thickness]))
    same(f"ASE frame {i} pbc", a.pbc, [True, True, False])
    same(f"ASE frame {i} time", a.info["Time"], times[i])
    same(f"ASE frame {i} step", a.info["Step"], steps[i])
    if a.info.get("time_from") != "forcing_start" or a.info.get("step_from") != "preparation_start":
        fail(f"ASE frame {i}: Time's and Step's origins not said: {a.info}")
    # ASE's own accessors: masses pi R^2, and get_velocities() = momenta / masses, not zeros
    same(f"ASE frame {i} get_masses()", a.get_masses(), np.pi * radius[ids] ** 2)
    same(f"ASE frame {i} get_velocities()", a.get_velocities()[:, :2], vel[i], rtol=4e-16,
         atol=1e-300)
print(f"ASE {ase.__version__}: {len(atoms)} frames of {n} disks equal run.h5")

# MDAnalysis on the LAMMPS dump.
import MDAnalysis as mda

u = mda.Universe(f"{export_dir}/packing.dump", format="LAMMPSDUMP")
if len(u.trajectory) != len(frames):
    fail(f"MDAnalysis: {len(u.trajectory)} frames, expected {len(frames)}")
order = np.argsort(u.atoms.ids)  # MDAnalysis keeps the file's order; compare by id
same("MDAnalysis ids", u.atoms.ids[order], ids + 1)
same("MDAnalysis types", u.atoms.types[order].astype(int), species[ids] + 1)
for ts, i in zip(u.trajectory, frames):
    same(f"MDAnalysis frame {i} positions", ts.positions[order, :2], pos[i], rtol=1e-6, atol=1e-5)
    same(f"MDAnalysis frame {i} box", ts.dimensions[:3], [L, L, thickness], rtol=1e-6)
    if ts.has_velocities:
        same(f"MDAnalysis frame {i} velocities", ts.velocities[order, :2], vel[i], rtol=1e-5,
             atol=1e-6)
    if ts.data.get("step", steps[i]) != steps[i]:
        fail(f"MDAnalysis frame {i}: step {ts.data['step']}, run.h5 {steps[i]}")
# ts.time in tau: where the frames are evenly spaced, dt = their spacing (as `wetsim export`
# says) and the first frame's time added.
spacing = np.diff(times[frames])
if len(frames) >= 2 and np.allclose(spacing, spacing[0], rtol=1e-9, atol=0):
    ut = mda.Universe(f"{export_dir}/packing.dump", format="LAMMPSDUMP", dt=float(spacing[0]))
    for ts, i in zip(ut.trajectory, frames):
        same(f"MDAnalysis frame {i} time with dt", ts.time + times[frames[0]], times[i], rtol=1e-12)
print(f"MDAnalysis {mda.__version__}: {len(u.trajectory)} frames equal run.h5 to float32 "
      f"(velocities {'read' if u.trajectory.ts.has_velocities else 'not read by this version'})")

# VTK on the .pvd's .vtu files.
import vtk
from vtk.util.numpy_support import vtk_to_numpy

collection = ET.parse(f"{export_dir}/packing.pvd").getroot().find("Collection")
datasets = collection.findall("DataSet")
if len(datasets) != len(frames):
    fail(f"VTK: the .pvd lists {len(datasets)} files, expected {len(frames)}")
bridges_seen = 0
for d, i in zip(datasets, frames):
    same(f"VTK .pvd timestep of frame {i}", float(d.get("timestep")), times[i])
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(f"{export_dir}/{d.get('file')}")
    reader.Update()
    g = reader.GetOutput()
    if g.GetNumberOfPoints() != n:
        fail(f"VTK frame {i}: {g.GetNumberOfPoints()} points, expected {n}")
    pd = g.GetPointData()
    same(f"VTK frame {i} points", vtk_to_numpy(g.GetPoints().GetData())[:, :2], pos[i])
    same(f"VTK frame {i} radius", vtk_to_numpy(pd.GetArray("radius")), radius[ids])
    same(f"VTK frame {i} velocity", vtk_to_numpy(pd.GetArray("velocity"))[:, :2], vel[i])
    same(f"VTK frame {i} species", vtk_to_numpy(pd.GetArray("species")), species[ids])
    disk = vtk_to_numpy(pd.GetArray("disk_id"))
    same(f"VTK frame {i} disk_id", disk, ids)
    same(f"VTK frame {i} time",
         vtk_to_numpy(g.GetFieldData().GetArray("TimeValue"))[0], times[i])
    lines = set()
    for c in range(g.GetNumberOfCells()):
        cell = g.GetCell(c)
        if cell.GetCellType() == vtk.VTK_LINE:
            a, b = disk[cell.GetPointId(0)], disk[cell.GetPointId(1)]
            lines.add((min(a, b), max(a, b)))
        elif cell.GetCellType() != vtk.VTK_VERTEX:
            fail(f"VTK frame {i}: cell {c} of type {cell.GetCellType()}")
    want = {(int(a), int(b)) for a, b in pairs[offset[i]:offset[i + 1]]}
    if lines != want:
        fail(f"VTK frame {i}: {len(lines)} bridge lines, run.h5 {len(want)} bridges, "
             f"{len(lines ^ want)} differ")
    bridges_seen += len(want)
print(f"VTK {vtk.vtkVersion.GetVTKVersion()}: {len(datasets)} frames equal run.h5, "
      f"{bridges_seen} bridges as lines")

# The time series.
csv = np.genfromtxt(f"{export_dir}/series.csv", delimiter=",", names=True, skip_header=1)
for name in h5["observables/series"]:
    same(f"series.csv {name}", csv[name], h5["observables/series/" + name][:])
print(f"series.csv: {len(csv)} rows of {len(csv.dtype.names)} columns equal run.h5")
