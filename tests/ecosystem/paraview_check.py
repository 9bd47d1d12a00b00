# pvpython --force-offscreen-rendering paraview_check.py SNAPSHOTS.xmf
# Opens a run's XDMF index in ParaView's Xdmf3ReaderS, Xdmf3ReaderT and the legacy XDMF reader
# and each snapshot file in the H5Part reader. Every reader must give every time step, the
# HDF5's point count, the scalar fields and a 3-component velocity, and at the last step exactly
# the HDF5's values (read with h5py). Exit 0 when all holds, 1 otherwise, 77 when h5py is
# missing.
import glob
import os
import sys

try:
    import h5py
    import numpy as np
except ImportError as e:
    print(f"skipped: {e}")
    sys.exit(77)

from paraview import servermanager
from paraview.simple import (ForceTime, H5PartReader, MergeBlocks, XDMFReader, Xdmf3ReaderS,
                             Xdmf3ReaderT)
from vtkmodules.util.numpy_support import vtk_to_numpy

xmf = sys.argv[1]
folder = os.path.dirname(os.path.abspath(xmf))
files = sorted(glob.glob(os.path.join(folder, "[0-9]" * 6 + ".h5")))
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def h5_step(path):
    with h5py.File(path, "r") as f:
        g = f["Step#0"]
        return float(g.attrs["Time"]), {k: np.asarray(g[k]) for k in g.keys()}


times = [h5_step(f)[0] for f in files]
t_last, last = h5_step(files[-1])
n = len(last["x"])
check(len(files) >= 2, f"{len(files)} snapshot files in {folder}")
scalars = ["vx", "vy", "p", "rho", "m", "id", "kind", "flags"]


def fetch_at(reader, t):
    return servermanager.Fetch(MergeBlocks(Input=ForceTime(Input=reader, ForcedTime=t,
                                                           IgnorePipelineTime=1)))


def check_dataset(name, data):
    check(data.GetNumberOfPoints() == n, f"{name}: {data.GetNumberOfPoints()} points (HDF5: {n})")
    if data.GetNumberOfPoints() != n:
        return
    pts = vtk_to_numpy(data.GetPoints().GetData())
    xyz = np.column_stack([last["x"], last["y"], last["z"]])
    check(np.array_equal(pts, xyz), f"{name}: the points are the HDF5's x y z")
    pd = data.GetPointData()
    for a in scalars:
        arr = pd.GetArray(a)
        check(arr is not None and np.array_equal(vtk_to_numpy(arr).astype(float),
                                                 last[a].astype(float)),
              f"{name}: {a} is the HDF5's")
    v = pd.GetArray("velocity")
    check(v is not None and v.GetNumberOfComponents() == 3, f"{name}: velocity has 3 components")
    if v is not None and v.GetNumberOfComponents() == 3:
        u = np.column_stack([last["vx"], last["vy"], np.zeros(n)])
        check(np.array_equal(vtk_to_numpy(v), u), f"{name}: velocity is (vx, vy, 0)")


for name, make in [("Xdmf3ReaderS", lambda: Xdmf3ReaderS(FileName=[xmf])),
                   ("Xdmf3ReaderT", lambda: Xdmf3ReaderT(FileName=[xmf])),
                   ("XDMFReader (legacy)", lambda: XDMFReader(FileNames=[xmf]))]:
    r = make()
    steps = list(r.TimestepValues) if r.TimestepValues else []
    check(np.allclose(steps, times, rtol=0, atol=1e-12),
          f"{name}: time steps {steps} (HDF5: {times})")
    check_dataset(name, fetch_at(r, t_last))

# ParaView's H5Part reader, file by file: each is a one-step H5Part file.
for f in files:
    r = H5PartReader(FileName=f)
    r.UpdatePipeline()
    _, step = h5_step(f)
    got = r.GetDataInformation().GetNumberOfPoints()
    check(got == len(step["x"]), f"H5PartReader {os.path.basename(f)}: {got} points")
    check("p" in r.PointData.keys(), f"H5PartReader {os.path.basename(f)}: has p")

print(f"steps {len(times)} points {n} failures {len(failures)}")
sys.exit(1 if failures else 0)
