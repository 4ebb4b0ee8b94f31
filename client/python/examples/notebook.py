#!/usr/bin/env python3
# %% [markdown]
# # frogger from a notebook
#
# Register a YCB mesh (with its convex pieces, for the physics check), refine a batch of
# candidates from a sampler, keep the best grasps by m·l*, and look at them: a histogram of the
# quality (plotted and printed), the best grasp's contacts on the object, and the server's
# picture of it (Render, when the server can draw). Plain Python with `# %%`
# cells (VS Code / Jupytext open it as a notebook); as a script:
#
#     venv/bin/python client/python/examples/notebook.py --target 127.0.0.1:50051 --out pictures/
#
# Without ../shared/ycb beside the repository it uses the built-in cup mesh (assets/objects).

# %%
import argparse
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed; in a notebook, drop this line
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import frogger_client as fc  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from learning_pipeline import StandInSampler  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
REPOSITORY = os.path.normpath(os.path.join(HERE, os.pardir, os.pardir, os.pardir))

parser = argparse.ArgumentParser(description="register a YCB mesh, refine, keep the best, plot")
parser.add_argument("--target", default="127.0.0.1:50051")
parser.add_argument("--ycb", default=os.path.join(REPOSITORY, os.pardir, "shared", "ycb",
                                                  "005_tomato_soup_can"))
parser.add_argument("--n", type=int, default=64, help="candidates in the batch")
parser.add_argument("--keep", type=int, default=5, help="best grasps to keep")
parser.add_argument("--max-evaluations", type=int, default=None)
parser.add_argument("--out", default=".", help="folder for the pictures and grasps.json")
args = parser.parse_args([] if "ipykernel" in sys.modules else None)
os.makedirs(args.out, exist_ok=True)

# %% Connect and register the object
client = fc.Client(args.target)
client.wait_for_ready(timeout=30.0)
robot = client.robot("allegro_rh")
meshes = sorted(glob.glob(os.path.join(args.ycb, "*.obj")))
if meshes:
    mesh = meshes[0]
    pieces = sorted(glob.glob(os.path.join(args.ycb, "collisions", "*.obj")))
else:  # the optional YCB data is absent
    mesh = os.path.join(REPOSITORY, "assets", "objects", "cup.obj")
    pieces = []
obj = client.register_object(mesh, convex_pieces=pieces)
print(f"{os.path.basename(mesh)}: {obj.id[:15]}…, {len(pieces)} convex pieces, "
      f"AABB {obj.aabb_min.round(3)} .. {obj.aabb_max.round(3)}")

# %% Refine a batch from the sampler (a learned model would go here)
radius = float(np.linalg.norm(np.maximum(np.abs(obj.aabb_min), np.abs(obj.aabb_max))))
candidates = StandInSampler(robot.nominal_q, radius, seed=0).batch(args.n)
options = {"seed": 0}
if args.max_evaluations:
    options["max_evaluations"] = args.max_evaluations
results = client.refine(robot, obj, candidates, options=options, progress=True)
print(f"feasible {int(results.feasible.sum())}/{len(results)}, "
      f"{len(results) / results.wall_time:.1f} candidates/s")

# %% Keep the best by score
best = results.best(args.keep)
for row in best:
    print(f"candidate {results.indices[row]}: m·l* {results.normalized_min_weight[row]:.3f}, "
          f"ε {results.epsilon[row]:.2e}")
results.save_json(os.path.join(args.out, "grasps.json"), object_spec=mesh)

# %% A histogram of the quality
fig, ax = plt.subplots(figsize=(5, 3))
finite = np.isfinite(results.normalized_min_weight)
ax.hist([results.normalized_min_weight[finite & results.feasible],
         results.normalized_min_weight[finite & ~results.feasible]], bins=20, stacked=True,
        label=["feasible", "infeasible"])
ax.set_xlabel("m·l* at q*")
ax.set_ylabel("candidates")
ax.legend()
fig.tight_layout()
fig.savefig(os.path.join(args.out, "quality.png"))
counts, edges = np.histogram(results.normalized_min_weight[finite], bins=8)
for count, lower, upper in zip(counts, edges[:-1], edges[1:]):  # the same, as text
    print(f"m·l* {lower:6.3f} .. {upper:6.3f} | {'#' * int(count)}")

# %% The best grasp: contacts and inward normals on the object's bounding box
fig = plt.figure(figsize=(4, 4))
ax = fig.add_subplot(projection="3d")
row = best[0] if len(best) else int(np.nanargmax(results.normalized_min_weight))
p, n = results.p_OC[row], results.n_O[row]
ax.scatter(p[:, 0], p[:, 1], p[:, 2], color="red")
ax.quiver(p[:, 0], p[:, 1], p[:, 2], n[:, 0], n[:, 1], n[:, 2], length=0.02, color="green")
corners = np.array([[x, y, z] for x in (obj.aabb_min[0], obj.aabb_max[0])
                    for y in (obj.aabb_min[1], obj.aabb_max[1])
                    for z in (obj.aabb_min[2], obj.aabb_max[2])])
ax.scatter(corners[:, 0], corners[:, 1], corners[:, 2], color="grey", s=4)
ax.set_title(f"candidate {results.indices[row]}, m·l* {results.normalized_min_weight[row]:.2f}")
fig.savefig(os.path.join(args.out, "best_grasp.png"))

# %% The server's picture of the best grasp: hand, object and contacts from four viewpoints
# (a server built with MuJoCo and OSMesa; in a notebook, a bare `picture` shows it inline)
try:
    picture = client.render(robot, obj, results.q[row], width=320, height=240)
    picture.save(os.path.join(args.out, "best_render.png"))
    print(f"rendered the best grasp: {picture.width}×{picture.height} px")
except fc.FroggerError as error:
    if error.code.name != "UNIMPLEMENTED":
        raise
    print(f"no picture from this server: {error.details}")
print(f"wrote {args.out}/quality.png, best_grasp.png, grasps.json "
      f"(frogger render {args.out}/grasps.json --png best.png draws the hand)")
client.close()
