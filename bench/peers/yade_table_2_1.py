# YADE (Debian package yade) on the Table 2.1 model, for fourd_bench dem: 31,250 spheres of
# radius 20 m in a hexagonal packing in the x-z plane (250 per row, 125 rows), held in the plane
# (translation along y and rotations about x and z blocked: the 2D disk model), cohesive
# frictional contacts (CohFrictMat: kn = E R = 24 GN/m, ks = 0.5 kn, friction 0.5, normal and
# shear cohesion 5 MPa, moments carried), gravity, Cundall's local damping 0.7 (NewtonIntegrator
# damping), rigid walls on the sides and the bottom. Prints "PEER particles contacts cycles s".
# Run: yade -jN -n -x yade_table_2_1.py [CYCLES]
import sys, time, math
from yade import utils

cycles = int(sys.argv[1]) if len(sys.argv) > 1 else 2000
r, nx, nz = 20.0, 250, 125
mat = O.materials.append(CohFrictMat(young=24e9 / r, poisson=0.5, density=2650, frictionAngle=math.atan(0.5),
                                     normalCohesion=5e6, shearCohesion=5e6, momentRotationLaw=True,
                                     isCohesive=True))
dz = r * math.sqrt(3.0)
for j in range(nz):
    for i in range(nx):
        x = r + 2 * r * i + (r if j % 2 else 0.0)
        z = (nz - 1 - j) * dz + r
        b = utils.sphere((x, 0, z), r, material=mat)
        b.state.blockedDOFs = 'yXZ'
        O.bodies.append(b)
width = 2 * r * nx + r
# Walls of a plain frictional material (cohesive walls crash YADE 2023.02a here).
wall_mat = O.materials.append(FrictMat(young=24e9 / r, poisson=0.5, density=2650, frictionAngle=math.atan(0.5)))
O.bodies.append(utils.wall(0, axis=0, sense=1, material=wall_mat))
O.bodies.append(utils.wall(width, axis=0, sense=-1, material=wall_mat))
O.bodies.append(utils.wall(0, axis=2, sense=1, material=wall_mat))
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(aabbEnlargeFactor=1.01), Bo1_Wall_Aabb()], verletDist=0.1 * r),
    InteractionLoop(
        [Ig2_Sphere_Sphere_ScGeom6D(interactionDetectionFactor=1.01), Ig2_Wall_Sphere_ScGeom()],
        [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=True, setCohesionOnNewContacts=False),
         Ip2_FrictMat_FrictMat_FrictPhys()],
        [Law2_ScGeom6D_CohFrictPhys_CohesionMoment(useIncrementalForm=True, always_use_moment_law=True),
         Law2_ScGeom_FrictPhys_CundallStrack()]),
    NewtonIntegrator(damping=0.7, gravity=(0, 0, -9.81)),
]
O.dt = 0.5 * utils.PWaveTimeStep()
O.run(20, True)
contacts = sum(1 for i in O.interactions if i.isReal and O.bodies[i.id1].shape.__class__.__name__ == 'Sphere'
               and O.bodies[i.id2].shape.__class__.__name__ == 'Sphere')
t0 = time.time()
O.run(cycles, True)
seconds = time.time() - t0
print("PEER %d %d %d %.6f" % (nx * nz, contacts, cycles, seconds))
sys.stdout.flush()
