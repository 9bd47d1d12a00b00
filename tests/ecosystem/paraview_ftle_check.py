# paraview_ftle_check.py FTLE.xdmf: ParaView's XDMF reader opens the FTLE field that sph-ftle
# wrote for the double gyre (ε = 0.1, t0 = 0, T = 15, on [0, 2] x [0, 1]): the grid spans the
# gyre's box in x and y (not y and z), and the field is high on the repelling LCS near x = 1
# (Shadden et al. 2005) and low in the core of the left gyre.
import sys

from paraview.simple import XDMFReader, servermanager

reader = XDMFReader(FileNames=[sys.argv[1]])
reader.UpdatePipeline()
data = servermanager.Fetch(reader)
bounds = data.GetBounds()
ok = True
if max(abs(bounds[0]), abs(bounds[1] - 2), abs(bounds[2]), abs(bounds[3] - 1), abs(bounds[4]),
       abs(bounds[5])) > 1e-9:
    print("bounds", bounds, "are not [0, 2] x [0, 1] x {0}")
    ok = False
ftle = data.GetPointData().GetArray("ftle")
if ftle is None:
    print("no point array 'ftle'")
    sys.exit(1)


def value(x, y):
    return ftle.GetValue(data.FindPoint(x, y, 0.0))


ridge = max(value(1.0 + 0.01 * k, 0.3) for k in range(11))
core = value(0.5, 0.5)
print(f"points {data.GetNumberOfPoints()}, bounds {bounds}, ridge {ridge:.3f}, core {core:.3f}")
if not ridge > 4 * core:
    print("the ridge near x = 1 does not stand out of the gyre's core")
    ok = False
sys.exit(0 if ok else 1)
