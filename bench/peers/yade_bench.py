# YADE side of the frostrock DEM benchmark: cohesive-frictional bonds
# (CohFrictMat, Law2_ScGeom6D_CohFrictPhys_CohesionMoment with moments) on the
# packing of `frostrock bench dem --packing`, bonded where the centre distance
# is <= 1.01*(r1 + r2) (interactionDetectionFactor 1.01 on the first step),
# local damping 0.7, timed over STEPS steps.
# Run: yade -n -x -j THREADS yade_bench.py   (env: PACKING, STEPS, DT, OUT)
import json
import math
import os
import time

packing = os.environ["PACKING"]
steps = int(os.environ.get("STEPS", "2000"))
dt = float(os.environ.get("DT", "0"))
out = os.environ.get("OUT", "")

O.materials.append(
    CohFrictMat(
        young=9e9,
        poisson=1.0 / 2.5,  # k_s/k_n of the brief's bond stiffness ratio 2.5
        frictionAngle=math.atan(0.5),
        density=2600.0,
        normalCohesion=40e6,
        shearCohesion=40e6,
        momentRotationLaw=True,
        isCohesive=True,
        label="rock",
    )
)
n = 0
with open(packing) as f:
    for line in f:
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        x, y, z, r = (float(v) for v in line.split())
        O.bodies.append(sphere((x, y, z), r, material="rock"))
        n += 1

ig = Ig2_Sphere_Sphere_ScGeom6D(interactionDetectionFactor=1.01)
bo = Bo1_Sphere_Aabb(aabbEnlargeFactor=1.01)
O.engines = [
    ForceResetter(),
    InsertionSortCollider([bo]),
    InteractionLoop(
        [ig],
        [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=True, setCohesionOnNewContacts=False)],
        [Law2_ScGeom6D_CohFrictPhys_CohesionMoment(useIncrementalForm=True, always_use_moment_law=True)],
    ),
    NewtonIntegrator(damping=0.7),
]
O.dt = dt if dt > 0 else 0.5 * PWaveTimeStep()
O.step()
# Bonds are made; from now on only touching pairs become new contacts.
ig.interactionDetectionFactor = 1.0
bo.aabbEnlargeFactor = 1.0
bonds = sum(1 for i in O.interactions if i.isReal)
t0 = time.time()
c0 = time.process_time()
O.run(steps, True)
wall = time.time() - t0
cpu = time.process_time() - c0
rep = {
    "code": "yade",
    "particles": n,
    "bonds": bonds,
    "steps": steps,
    "threads": O.numThreads,
    "wall_s": wall,
    "particle_steps_per_s": n * steps / wall,
    # process CPU seconds, all threads (on a crowded machine wall > cpu/threads)
    "cpu_s": cpu,
    "time_step_s": O.dt,
}
print(json.dumps(rep))
if out:
    with open(out, "w") as f:
        json.dump(rep, f)
