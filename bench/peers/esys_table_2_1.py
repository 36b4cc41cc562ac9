# ESyS-Particle (Debian package esys-particle) on the Table 2.1 model, for fourd_bench dem:
# 31,250 rotational disks of radius 20 m in a hexagonal packing (2D computations), bonded by
# brittle rotational bonds (RotBondPrms: normal stiffness 24 GN/m, shear 12 GN/m, breaking at
# 5 MPa x the disk diameter), frictional contacts once broken (RotFrictionPrms, mu 0.5), gravity,
# local damping 0.7, elastic walls on the sides and the bottom.
# Prints "PEER particles contacts cycles seconds".
# Run: ESYS_WORKERS=N mpirun -np N+1 esysparticle esys_table_2_1.py [CYCLES] (a master and N workers)
import os, sys, time, math
from esys.lsm import *
from esys.lsm.util import Vec3, BoundingBox
from esys.lsm.geometry import TaggedIdConnection

cycles = int(sys.argv[1]) if len(sys.argv) > 1 else 2000
r = 20.0
nx = int(sys.argv[2]) if len(sys.argv) > 2 else 250
nz = int(sys.argv[3]) if len(sys.argv) > 3 else 125
dz = r * math.sqrt(3.0)
width, depth = 2 * r * nx + r, 2 * r + dz * (nz - 1)
workers = int(os.environ.get("ESYS_WORKERS", "1"))
sim = LsmMpi(numWorkerProcesses=workers, mpiDimList=[workers, 1, 1])
sim.initNeighbourSearch(particleType="RotSphere", gridSpacing=2.5 * r, verletDist=0.1 * r)
sim.force2dComputations(True)
sim.setSpatialDomain(BoundingBox(Vec3(-2 * r, -2 * r, -r), Vec3(width + 2 * r, depth + 2 * r, r)))
mass = 2650 * math.pi * r * r
dt = 0.5 * 2.0 * math.sqrt(mass / (6 * 36e9))
sim.setTimeStepSize(dt)
sim.setNumTimeSteps(cycles + 20)
disks = []
for j in range(nz):
    for i in range(nx):
        x = r + 2 * r * i + (r if j % 2 else 0.0)
        y = depth - (r + dz * j)  # y up
        p = RotSphere(id=len(disks), posn=Vec3(x, y, 0), radius=r, mass=mass)
        p.setTag(1)
        disks.append(p)
sim.createParticles(disks)
# bonds between touching neighbours (the hexagonal lattice's three forward neighbours)
def index(i, j):
    return j * nx + i
bonds = []
for j in range(nz):
    for i in range(nx):
        if i + 1 < nx: bonds.append((index(i, j), index(i + 1, j)))
        if j + 1 < nz:
            if j % 2 == 0:
                bonds.append((index(i, j), index(i, j + 1)))
                if i > 0: bonds.append((index(i, j), index(i - 1, j + 1)))
            else:
                bonds.append((index(i, j), index(i, j + 1)))
                if i + 1 < nx: bonds.append((index(i, j), index(i + 1, j + 1)))
sim.createConnections([TaggedIdConnection(a, b, 0) for a, b in bonds])
strength = 5e6 * 2 * r
sim.createInteractionGroup(RotBondPrms(name="bonds", normalK=24e9, shearK=12e9, torsionK=0, bendingK=0,
                                       normalBrkForce=strength, shearBrkForce=strength, torsionBrkForce=1e30,
                                       bendingBrkForce=1e30, tag=0, scaling=False))
sim.createInteractionGroup(RotFrictionPrms(name="friction", normalK=24e9, dynamicMu=0.5, shearK=12e9,
                                           staticMu=0.5, scaling=False))
sim.createExclusion("bonds", "friction")
sim.createGravity(GravityPrms(name="gravity", acceleration=Vec3(0, -9.81, 0)))
sim.createInteractionGroup(LocalDampingPrms(name="damping", viscosity=0.7))
sim.createWall(name="left", posn=Vec3(0, 0, 0), normal=Vec3(1, 0, 0))
sim.createWall(name="right", posn=Vec3(width, 0, 0), normal=Vec3(-1, 0, 0))
sim.createWall(name="bottom", posn=Vec3(0, 0, 0), normal=Vec3(0, 1, 0))
for w in ("left", "right", "bottom"):
    sim.createInteractionGroup(NRotElasticWallPrms(name=w + "_spring", wallName=w, normalK=24e9))
for step in range(20):
    sim.runTimeStep()
t0 = time.time()
for step in range(cycles):
    sim.runTimeStep()
seconds = time.time() - t0
sim.exit()
print("PEER %d %d %d %.6f" % (nx * nz, len(bonds), cycles, seconds))
sys.stdout.flush()
