# python3 meshio_check.py SNAPSHOTS.xmf
# Reads a run's XDMF index with meshio's TimeSeriesReader: every time step, the HDF5's point
# count, the scalar fields, a 3-component velocity and, at the last step, exactly the HDF5's
# values (read with h5py). Exit 0 when all holds, 1 otherwise, 77 when meshio or h5py is missing.
import glob
import os
import sys

try:
    import h5py
    import meshio
    import numpy as np
except ImportError as e:
    print(f"skipped: {e}")
    sys.exit(77)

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


steps = [h5_step(f) for f in files]
with meshio.xdmf.TimeSeriesReader(xmf) as reader:
    points, cells = reader.read_points_cells()
    check(reader.num_steps == len(files), f"{reader.num_steps} time steps (files: {len(files)})")
    for k in range(reader.num_steps):
        t, point_data, _ = reader.read_data(k)
        h5_t, h5 = steps[k]
        n = len(h5["x"])
        check(abs(t - h5_t) <= 1e-12, f"step {k}: t = {t} (HDF5: {h5_t})")
        for a in ["vx", "vy", "p", "rho", "m", "id", "kind", "flags"]:
            check(a in point_data and len(point_data[a]) == n, f"step {k}: {a} has {n} values")
        v = point_data.get("velocity")
        check(v is not None and v.shape == (n, 3), f"step {k}: velocity is {n} x 3")
    # The geometry meshio returns is the first grid's; the last step's values are checked here.
    t, point_data, _ = reader.read_data(reader.num_steps - 1)
    _, last = steps[-1]
    n = len(last["x"])
    for a in ["vx", "vy", "p", "rho", "m"]:
        check(np.array_equal(point_data[a], last[a]), f"last step: {a} is the HDF5's")
    check(np.array_equal(point_data["velocity"],
                         np.column_stack([last["vx"], last["vy"], np.zeros(n)])),
          "last step: velocity is (vx, vy, 0)")
    first = steps[0][1]
    check(points.shape == (len(first["x"]), 3) and
          np.array_equal(points, np.column_stack([first["x"], first["y"], first["z"]])),
          f"points {points.shape}: the first step's x y z")
    check(sum(len(c.data) for c in cells) == len(first["x"]), "one vertex cell per particle")

print(f"meshio: steps {len(steps)} failures {len(failures)}")
sys.exit(1 if failures else 0)
