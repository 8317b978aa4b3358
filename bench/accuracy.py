#!/usr/bin/env python3
"""The accuracy report: every refraction mode and portal mapping against the ray-traced reference.

    python3 bench/accuracy.py [--vitrum build/apps/vitrum/vitrum] [--size 480x270]
                              [--out docs/accuracy] [--doc docs/ACCURACY.md] [--jobs 2]

For each view below it traces the reference once (`vitrum trace`, 1 ray a pixel through its
centre, the rasterizer's pixel centres), renders the rasterizer's image in every refraction
mode x portal mapping, compares each with the reference over the reference's mirror and glass
mask, with the geometric error of the world points, and writes docs/ACCURACY.md (fully
regenerated) with the figures' PNGs under --out. It prints the summary on stdout and progress
on stderr. Python 3 standard library only. Run from anywhere; paths are taken relative to the
repository. Build first: cmake --build build --target vitrum.
"""
import argparse
import concurrent.futures
import datetime
import json
import os
import platform
import shlex
import shutil
import statistics
import struct
import subprocess
import sys
import time
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# The refraction modes to measure, in table order; those the binary refuses are skipped.
MODES = ["vertex", "paper", "paper-center", "axis", "apparent-depth", "none"]
MAPPINGS = ["projective", "grid:1", "grid:2", "grid:4", "grid:10"]

# The aims the default mode is held to (issue 4): on every view a mean geometric error within
# AIM_GEOMETRY pixels and a masked PSNR above AIM_PSNR dB; views of mirrors only, AIM_PSNR_MIRROR.
AIM_GEOMETRY = 1.0
AIM_PSNR = 35.0
AIM_PSNR_MIRROR = 40.0
# Not an aim of the issue, but the mean geometric error only covers the points it could match:
# more than this fraction of the reference's masked points missing or unmatched is a failure too.
AIM_HOLES = 0.01
# Issue 10's aim: black holes, masked pixels drawn black (largest channel <= BLACK_CODE) where
# the reference is not (largest channel > LIT_CODE), at most this share of the mask.
AIM_BLACK_HOLES = 0.01
BLACK_CODE = 8
LIT_CODE = 24
# Shown beside them, not an aim: the same count with drawn pixels up to this code. Glass drawn
# over a black portal image keeps its tint and highlight, 9 to 12 of 255, which BLACK_CODE
# lets through; to the eye those pixels are holes as well.
NEAR_BLACK_CODE = 16

# The eye of the pool views: DISTANCE metres from the middle of the water's surface, tilted
# from the vertical towards +Z. Straight down is 0.2 degrees off, since the CLI keeps +Y up.
POOL_SURFACE = (0.0, -0.1, 0.0)
POOL_DISTANCE = 3.0


def looking(eye, target):
    return ["--eye", "%.4f,%.4f,%.4f" % eye, "--target", "%.4f,%.4f,%.4f" % target]


# The middles of the glass figures (scenes/make_examples.py): the cube's, the cylinder's, the
# slab's.
CUBE = (0.0, 1.151, 0.0)
CYLINDER = (0.0, 1.251, 0.0)
SLAB = (0.0, 0.901, 0.0)


def pool_view(degrees):
    import math
    a = math.radians(max(degrees, 0.2))
    x, y, z = POOL_SURFACE
    eye = (x, y + POOL_DISTANCE * math.cos(a), z + POOL_DISTANCE * math.sin(a))
    return ["--camera", "above", "--eye", "%.4f,%.4f,%.4f" % eye,
            "--target", "%.4f,%.4f,%.4f" % POOL_SURFACE]


# (name, scene relative to the repository or None for the built-in one, camera options,
#  kind: "glass" or "mirror" (the PSNR aim), what it shows)
VIEWS = [
    ("pool-0", "scenes/water_pool.glb", pool_view(0), "glass",
     "the pool from straight above (0.2 deg from the vertical)"),
    ("pool-30", "scenes/water_pool.glb", pool_view(30), "glass", "the pool at 30 deg"),
    ("pool-60", "scenes/water_pool.glb", pool_view(60), "glass", "the pool at 60 deg"),
    ("pool-80", "scenes/water_pool.glb", pool_view(80), "glass", "the pool at 80 deg (grazing)"),
    ("pool-under", "scenes/water_pool.glb", ["--camera", "under_water"], "glass",
     "the eye under water looking up at the surface (camera under_water)"),
    ("slab-0", "scenes/glass_slab.glb", ["--camera", "deg0"], "glass",
     "the glass slab head-on (camera deg0)"),
    ("slab-30", "scenes/glass_slab.glb", ["--camera", "deg30"], "glass",
     "the slab at 30 deg incidence (camera deg30)"),
    ("slab-60", "scenes/glass_slab.glb", ["--camera", "deg60"], "glass",
     "the slab at 60 deg incidence (camera deg60)"),
    ("cube-front", "scenes/glass_cube.glb", ["--camera", "front"], "glass",
     "glass_cube.glb, one face head-on (camera front)"),
    ("cube-corner", "scenes/glass_cube.glb", ["--camera", "corner"], "glass",
     "glass_cube.glb, three faces (camera corner)"),
    ("default-cube", None, ["--camera", "cube"], "glass",
     "the built-in scene's glass cube (camera cube)"),
    ("cube-above", "scenes/glass_cube.glb", looking((0, CUBE[1] + 1.5, 1.5), CUBE), "glass",
     "glass_cube.glb from above at 45 deg"),
    ("cube-low", "scenes/glass_cube.glb", looking((0.4, 0.95, 1.9), CUBE), "glass",
     "glass_cube.glb from low, just above the pedestal's top"),
    ("cube-grazing", "scenes/glass_cube.glb", looking((0.0, 1.43, 2.2), (0.0, 1.39, 0.0)),
     "glass", "glass_cube.glb with its top face at grazing incidence"),
    ("slab-75", "scenes/glass_slab.glb",
     looking((2.4 * 0.96593, SLAB[1], 2.4 * 0.25882), SLAB), "glass",
     "the slab at 75 deg incidence"),
    ("cylinder", "scenes/glass_cylinder.glb", ["--camera", "front"], "glass",
     "the 24-sided glass cylinder (camera front)"),
    ("cylinder-above", "scenes/glass_cylinder.glb",
     looking((0.0, CYLINDER[1] + 1.5, 1.0), CYLINDER), "glass", "the cylinder from above"),
    ("cylinder-close", "scenes/glass_cylinder.glb",
     looking((0.2, CYLINDER[1] + 0.1, 0.9), CYLINDER), "glass", "the cylinder from close"),
    ("prism-front", "scenes/glass_prism.glb", ["--camera", "front"], "glass",
     "the hexagonal glass prism (camera front)"),
    ("prism-above", "scenes/glass_prism.glb", ["--camera", "above"], "glass",
     "the prism from above (camera above)"),
    ("prism-in-mirror", "scenes/glass_prism.glb", ["--camera", "in_mirror"], "glass",
     "the prism seen in a standing mirror (camera in_mirror)"),
    ("mirrors", "scenes/facing_mirrors.glb", ["--camera", "corridor"], "mirror",
     "two facing mirrors (camera corridor)"),
    ("default-mirror", None, ["--camera", "mirror"], "mirror",
     "the built-in scene's wall mirror (camera mirror); the glass cube's corner is in the "
     "frame at the lower left, and in the mask"),
]

READING = """\
## Reading the numbers

This section is fixed text in bench/accuracy.py, written after looking at the pictures and the
numbers of a run on llvmpipe (480x270, depth 6, portal images 256^2, every mode); the tables
above and below are regenerated.

**Since then** (the run of 2026-12-16, adaptive portal images, 23 views): the nine views added
for glass (the cube from above, low and grazing, the slab at 75 deg, the cylinder from above
and close, the hexagonal prism from the front, from above and in a mirror) and the *black
holes* column. Black holes stay at or under 1 % of the mask on all 23 views (the most:
pool-under, 0.98 %). cylinder-above had 1.2 %, black slivers on its edge faces, whose views
the view budget (`--max-views 128`) cuts: glass seen from air with its views cut is now seen
through, unbent, instead of black. Inside the cylinder a cut face stays black: near-black
wedges (11 of 255 at the darkest, just above the count's 8) remain at its top rim, and with
`--max-views 1000` they go. The *near black* column (drawn up to 16 of 255) shows what the
count's 8 lets through: the cylinder 1.9 %, cylinder-close 0.8 %, cylinder-above 0.7 %. On the
cylinder from the front they are a line three pixels high along the top rim, where the side
faces' views inside the glass meet the top cap edge-on (too small for a view of its own: it
stays 1.0 % at `--max-views 400`), and, under the view budget, spots near its foot.
pool-under gained its refraction view: the surface's middle and
corners are totally reflected from there, its part nearest the eye is not, and the planner now
looks there (11.7 dB and 1.07 px before, 24.1 dB and 0.67 px now). Vertex mode now goes to
views worth 0.002 of the frame, not 0.001: slab-60 rose from 19.9 to 20.7 dB and 0.53 to 0.31
px, cube-low from 26.0 to 26.7 dB, no view fell by more than 0.21 dB. Views warped through
parallel planes now tessellate only what they can show (BENCHMARKS.md): no view moved by more
than 0.11 dB or 0.01 px but cube-above, 28.45 to 27.67 dB, one row at Snell's rim of the
cube's bottom face. Faint views (a path's weight under 0.5) now get fewer texels a
pixel: no view moved by more than 0.05 dB or 0.01 px. Reflections inside warped views are
now exact where they are worth 3 % of the frame (`--exact-reflection-min-worth`), each beside
its `axis` fallback, which fills, pixel by pixel, what the exact chain has no path to (README
"Portals"); chains also gained a second solver start and culling planes. Against the run
before, no view lost: the pool's walls in the water's side faces are exact now (pool-0 23.5 to
25.5 dB and 1.27 to 0.98 px, pool-30 22.3 to 26.2 dB and 1.22 to 0.76 px, pool-60 1.63 to 1.01
px), and the cylinder's refraction chains gained from the solver's start (cylinder-close 18.6
to 20.8 dB and 0.90 to 0.50 px). The median over views of the mean geometric error is 0.67 px
(was 0.72); 17 of the 23 views are within 1 px. The glass cube's internal reflections are worth
1 to 3 % of the frame here and stay `axis`: the worst views are still cube-corner (4.0 px),
cylinder-above (3.1 px) and cube-above (2.1 px). With `--exact-reflection-min-worth 0.002`
(every reflection worth vertex mode exact; measured on these views at the same commit) the
median falls to 0.57 px and the worst to 1.72 px (cube-above): cube-corner 16.1 to 21.1 dB and
4.01 to 1.06 px, cube-low 26.7 to 30.7 dB, slab-60 20.7 to 25.9 dB; three views lose PSNR
while their geometric error falls: cylinder-above 21.0 to 18.6 dB (its 24 faces give 410
candidates for 128 views, and views under the fallbacks are cut, showing black where the
exact views have nothing; with `--max-views 1000` it gains 4 dB instead), prism-above 29.2 to
27.1 dB (a dotted dark line where exact and fallback meet along an inner edge of the top face)
and cube-above 27.7 to 26.7 dB. That is not the default because of its cost (BENCHMARKS.md,
"exact reflections"): the walk-through of the default scene took three times as long. Then
the points: a pixel seen through a portal now takes the point blended from the four texels of
the portal image's points that its colour is filtered from, where they lie on one surface, and
the nearest texel's across a silhouette (README, "The program"). The pictures are unchanged to the
last digit, and the geometric error fell on every view: most of it was that half-texel readout.
The median over views is 0.30 px (was 0.67), 20 of the 23 views are within 1 px (17 before):
pool-under 0.67 to 0.04 px, slab-60 0.31 to 0.02, cube-front 0.24 to 0.04, the mirrors 0.48 to
0.13, pool-0 0.98 to 0.32. Above 1 px stay the glass cube's internal reflections and the
cylinder's cut views: cube-corner 3.61 px, cylinder-above 2.46, cube-above 1.74 (the figures
at `--exact-reflection-min-worth 0.002` above are with the old readout). The
paragraphs below keep
the first run's reading of the original views; some of their figures have moved since (pool-0
from 1.75 to 0.98 px): where they differ, the tables are right.

**Then** (2026-12-21): the refracted-path solver is compiled once (BENCHMARKS.md, "A/B: the
solver compiled once"), with the same pictures (every figure within 0.01 of the run above,
which stands). Measured at that commit, beside the report: cylinder-above is not held back by
its cut views, as said above. With `--max-views 1000` it gains 5.3 dB and stays at 2.53 px;
with every reflection exact as well (`--exact-reflection-min-worth 0`) it is 0.42 px and
24.2 dB. Its error lies in bands over the far half of the top cap: the side faces' total
internal reflections seen through the top, each worth under 3 % of the frame and so `axis`,
as the cube's are. With exact reflections from 0.2 % of the frame
(`--exact-reflection-min-worth 0.002`) every one of the 23 views is within 1 px (the worst
cube-above, 0.82 px; the median 0.24 px, against 0.30 at the default) and the masked PSNR
averaged over the views rises by 0.65 dB, but three views lose: cylinder-above 21.0 to 18.6 dB
(views under the fallbacks cut by the view budget), prism-above 29.2 to 27.1 dB and cube-above
27.7 to 26.7 dB (dotted and saw-toothed seams where an exact image ends and its fallback
begins). From 1 %, 22 of the 23 are within 1 px (not cylinder-above). The default stays at 3 %
for the frame time near the glass cube (BENCHMARKS.md).

**Later that day**: a portal's edge pixels no longer show what lies beside it. A view that sees
from inside a glass volume draws the volume's faces alone, so around a face's outline its image
shows the background; a pixel on the face's edge, filtered from the texels there, showed it too:
the dotted lines along the inner edges of the cube and the prism seen from above. Lookups into
such images now stay inside the outline, far enough in that all four filtered texels are
(README, "Portals"). cube-above 27.67 to 27.99 dB, prism-above 29.22 to 29.55 dB, pool-under
24.11 to 24.27 dB; every other view within 0.05 dB (cube-front and prism-front lose that much:
their faces' last texels were right beyond the outline) and every geometric error as it was.
pool-under's black holes went from 0.98 to 1.00 % (0.998 %).

**Later still** (2026-12-22): chains with one reflecting plane whose refracting planes unfold
parallel across it (the cube's and the prism's top and bottom with a side face's total internal
reflection between them, a side face and the opposite one with the bottom's) are solved as that
stack, by the 1-D solver for the point mirrored and one trace, not by Gauss-Newton (README,
"Portals"): the same paths to parts of a pixel, in less time. Every view's masked PSNR and
mean geometric error is within 0.01 of the run above but pool-30, 26.22 to 26.19 dB (its walls'
reflections: the tiles' grout moved by parts of a pixel in some 1,600 pixels). With exact
reflections from 1 % of the frame the views moved by up to 0.2 dB either way (prism-above 28.47
to 28.67 dB, cube-corner 20.41 to 20.35; the mean over the views 25.61 to 25.62 dB), and from
0.2 % by as much (prism-above 27.18 to 27.32 dB, cube-corner 21.04 to 20.98 dB and 0.51 to
0.52 px), every view still within 1 px.

**Then** (2026-12-22, a88649e): where a chain that unfolds has no path, its stack's path goes
on, and the triangles are cut where the chain's order breaks (its margin crosses 0), not
dropped whole; elsewhere a vertex without a path is placed through the first plane to the point
mirrored back across the chain's reflecting planes; a chain view's geometry is cut into pieces
near its image; an exact reflection's fallback keeps its lookups inside the portal's outline
(README, "Portals"). At the default the pool's walls gain most (pool-0 25.47 to 28.18 dB and
0.32 to 0.23 px, pool-30 26.19 to 27.53 dB, pool-60 0.46 to 0.40 px: the walls' reflections
were cut at whole tessellated triangles), the cylinder 0.1 dB; no view lost. The median over views of the mean geometric error is 0.26 px (was 0.30); still over
1 px: cube-corner 3.61, cylinder-above 2.46, cube-above 1.74, whose internal reflections are
worth under 3 % of the frame and drawn `axis`. Measured on these views at 4280ba1 (the commit
before the fallback's clamp) with a script of the same settings: with exact reflections from 1 %
of the frame 22 of the 23 are within 1 px (median 0.21 px; cube-corner 3.61 to 0.58 px,
cube-above 1.74 to 0.78 px, default-cube 0.88 to 0.29 px; not cylinder-above, whose 24 faces'
reflections are worth less), the masked PSNR averaged over the views 26.01 dB against 25.43,
no view lower than the default by more than 0.2 dB; from 0.2 % all 23 (the worst cube-above,
0.78 px; median 0.20 px), the average 26.78 dB (25.87 at 6b89c8f): the seams where exact
images ended are gone (slab-30 23.92 to 30.20 dB, slab-60 25.86 to 27.17, prism-above 27.32
to 29.33, cube-corner 20.98 to 22.16), but cylinder-above still loses 2 dB to the views cut
under its fallbacks. The default stays at 3 % for the frame time (BENCHMARKS.md, "A/B: chains
cut where their paths end, into pieces near the image").

**Then** (2026-12-24): vertex mode is tessellated by its bend (one segment per 16 px of a warped
edge, not 8, and the warped curve within 0.1 px of its chords, not 0.25), which paid for exact
reflections from 1 % of the frame by default, not 3 % (README, "Portals"; BENCHMARKS.md, "A/B:
vertex mode tessellated by its bend, and exact reflections from a hundredth"). 22 of the 23
views are now within 1 px (20 before) and the median over views of the mean geometric error is
0.21 px (was 0.26); the masked PSNR averaged over the views 25.43 to 26.00 dB. The glass cube's
inner reflections, worth 1 to 3 % of the frame, are exact: cube-corner 16.04 to 21.27 dB and
3.61 to 0.59 px, cube-above 1.74 to 0.78 px, cube-low 26.69 to 31.31 dB, default-cube 28.27 to
30.82 dB and 0.88 to 0.29 px, prism-above 0.81 to 0.31 px, default-mirror 26.56 to 27.43 dB (the
cube seen in the mirror). No view lost more than 0.14 dB (pool-80, 26.65 to 26.51; cube-above
27.99 to 27.89) or 0.05 px (cylinder-above). Still over 1 px: cylinder-above, 2.51 px, whose
24 faces' reflections are worth under 1 % each and stay `axis`; from 0.5 % it is 0.71 px (the
cost: BENCHMARKS.md). The tessellation alone, with exact reflections still from 3 %, moved no
view by more than 0.1 dB or 0.05 px.

**Later that day**: a reflection inside a warped view is drawn from the `axis` camera turned
about the point of the view's plane through which it sees the reflection's middle, not about
where the eye looks (README, "Portals"). `axis` is paraxial, right only near the point it turns
about, and every view's internal reflections (alone, or as an exact reflection's fallback)
came from one camera turned about the middle of the screen. Now all 23 views are within 1 px
(the worst cylinder-above, 2.51 to 0.90 px), the median over views 0.19 px (was 0.21), and the
masked PSNR averaged over the views 26.00 to 27.30 dB: prism-above 29.50 to 34.19 dB,
prism-front 24.40 to 28.72, slab-30 23.91 to 28.41, slab-60 20.73 to 24.38, pool-60 20.49 to
24.13, pool-0 28.17 to 30.58, cube-above 27.89 to 29.84 dB. Three views lose: cube-low 31.31 to
29.22 dB and 0.06 to 0.19 px (a stripe of the top face's reflection near the cube's top left
corner, some 110 pixels, one stripe off), cube-corner 21.27 to 21.00 dB and 0.59 to 0.82 px,
slab-60 0.02 to 0.35 px (the slab's thin top and bottom faces, seen in its inner reflections,
a strip a pixel or two high; its PSNR rose by 3.7 dB), and slab-75's unmatched points rose
from 1.2 to 3.6 %.

**What is measured.** Each number compares the rasterizer's image with the ray-traced
reference of the same camera, pixel centres, shading and depth bound, over the reference's
mask (pixels whose centre ray first meets a mirror or glass face), so that the pixels outside
the portals, which agree, do not dilute them. *Masked PSNR* and *SSIM* compare colours. The
*geometric error* compares places: for each masked pixel, how many pixels from it the exact
refraction shows the world point the rasterizer drew there; it is the number that isolates the
method. PSNR also counts every edge of the patterned backdrops and tiles that moves by a pixel,
so on these views a method has to be right to a fraction of a pixel to pass 35 dB: no mode
does, and on the mirrors (exact by construction) the resolution of the portal images alone
keeps PSNR under 40 dB at 256^2 (the table of portal resolutions above). *Unmatched* points are
drawn points that the reference shows nowhere within the search radius; *missing* are masked
pixels where the reference shows a surface and the rasterizer drew none (a path it stopped,
drawn black). Both are left out of the mean, so look at them beside it.

**vertex** (the default) draws from the real eye with every vertex moved to where exact
refraction shows it, through chains of up to four flat interfaces: it is the nearest to the
truth on 8 of the 13 views with glass and its median geometric error is under a pixel, a fifth of
a pixel through the cube's front face and the pool floor seen past its walls (the GL test
`Reference.VertexModeDrawsThePoolFloorWithinAPixelOfTheTruth`: 0.19 px). Where it misses the
aim it is because a path leaves what the warp can follow: the reflections seen inside a
warped view (the pool's walls, which the water's side faces reflect totally from inside; the
cube's internal reflections) are drawn from the `axis` camera of that point in the tree, so
pool-0 to pool-60 keep 1.2 to 1.8 px, mostly along the basin's edges, default-cube 1.0 px and
cube-corner 3.75 px (worse than axis on both: paths entering the top face and meeting a side face beyond the
critical angle are clipped in the warped view and shown by the approximate reflection
instead). Its SSIM is the best by far (worst 0.64, against 0.06 to 0.18 for the others): the
tiles and backdrops stay in register. On the slabs it is within a tenth of a pixel of `axis`
(0.33 to 0.48 px against 0.29 to 0.40), and at 512^2 portal images slab-0 halves to 0.17 px:
the portal image's resolution, not the method, is what is left there.

**paper** (Eq. 13: the camera turned rigidly about the portal point P, keeping the distance
|P - O|) is exact only along the one ray through P, and it has no magnification at all: at
normal incidence the rotation is the identity, so paper draws what `none` draws (pool-0,
slab-0: the same geometric error as none). Looking into the pool from above, the bottom is
drawn where it is, not where it appears, about 7 px off at this size; the error grows away
from P and with the angle of incidence (the cube seen across its corner, the cylinder's
oblique faces). One more failure is the per-portal decision: the mode's one ray decides total
internal reflection for the whole portal. Under water (pool-under) the central ray is beyond
the critical angle, so the whole surface becomes a mirror and Snell's window (the sky in the
reference's upper third) is missing; in slab-60 the camera reflected in the slab's side face
meets the back face's centre beyond the critical angle, so a strip of the slab along its
left edge is black (the *missing* column) where the reference shows the backdrop. **paper-center**
is the same rotation about the portal's centre: worse wherever the camera does not look at the
centre (slab-60, cube-corner: 7 to 9 px). **axis** also moves the displaced camera along the
refracted ray to n2/n1 of the distance, which is the paraxial apparent-depth eye: it gets the
magnification at normal incidence right (slab-0, cube-front: a fifth to a third of a pixel,
the same as apparent-depth) and stays the nearest to the truth on most views, but it is still
one rigid camera a portal: wrong off its ray by an amount that grows with the field of view
over the portal (the pool fills the view: 1.6 to 4 px) and with the same all-or-nothing total
internal reflection (many holes under water). **apparent-depth** keeps the real eye and scales
what lies behind the plane along its normal by n1/n2: right for rays along the normal and close
to it near normal incidence (slab-0, cube-front), but the apparent depth of a point really
depends on the angle of its ray, so the error grows with the angle of incidence at each pixel:
from the pool at 60 and 80 degrees it is worse than no refraction at all (13 and 9 px). Inside
a volume the scale moves the exit faces too, so near the silhouettes of the cube and the
cylinder rays through the entry face find no exit face: black holes along their sides
(thousands of missing pixels). **none** passes straight through: its error is the refraction
itself, the baseline the others should beat, and it uses no portal image, so every mapping
gives the same numbers. (Under water the planner still turns the faces whose central ray is
beyond the critical angle into mirrors in this mode too, so `none` draws there nearly the
picture apparent-depth draws, rather than passing straight through.) A volume seen through two faces (the cubes, the cylinder, the slab)
compounds two approximations.

**grid:N** replaces the per-pixel projective division by the paper's grid: texture
coordinates at the (N + 1)^2 corners of a grid over the portal, interpolated linearly in
screen space between them. The perspective mapping is linear in screen space only where
the portal is parallel to the image plane: head-on portals lose little even at grid:1
(slab-0 nothing measurable, cube-front a quarter of a pixel), while portals seen at an angle bend by a sizeable fraction of a cell:
grid:1 is the paper's Figure 8 (slab-60 and the facing mirrors, about 12 to 13 px; the pool at
80 degrees), and the error falls quickly with N (grid:4 about 1 to 2 px there, grid:10 within a
few tenths of a pixel of projective). The grid applies at every level of recursion, so the
portals seen obliquely inside a child view (the basin's walls through the water) add to it
even when the first portal is head-on. Projective mapping adds nothing to the mode's own error.

**Differences that are not the method.** (1) Portal image resolution: every portal image is
256^2 and is magnified where a portal covers more pixels than that (the facing mirrors, the
pool), which blurs it and shifts points by a fraction of a pixel; the mirrors, exact in method,
stay under 40 dB at 256^2 (see the resolution table). (2) Texture filtering: the tracer picks
its mip level from a ray cone, isotropic, carried through mirrors and glass; the rasterizer's
level comes from screen derivatives, and inside a portal from the portal image's own pixels,
which are then resampled: the tiles and grid lines seen through the water differ by a few
codes even where the geometry agrees.
(3) No anti-aliasing in either image (one ray, one sample a pixel): every edge that moves by a
sub-pixel amount changes whole pixels. The mask confines the metrics to the mirror and glass
pixels, and the geometric error compares world points, not colours, so neither (2) nor (3)
enters it; they do lower masked PSNR and SSIM even for an exact method. (4) Recursion: the
rasterizer stops where the tracer does not (portals under 4 pixels, the product of tints below
1/255, at most --max-views portal views a frame); the budget of 128 portal views is reached on
most of the glass views here (each view's heading says; the volumes' internal reflections
multiply), which cuts the deepest views first; raising it to 2000 did not change slab-60's
numbers.
"""


def run(command, check=True):
    """Runs command; returns (rc, stdout, stderr)."""
    p = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if check and p.returncode != 0:
        sys.exit("accuracy: failed (%d): %s\n%s" % (p.returncode, shlex.join(command),
                                                   p.stderr.strip()))
    return p.returncode, p.stdout, p.stderr


def read_png(path):
    """(width, height, channels, rows of bytes) of an 8-bit PNG, unfiltered, with no library."""
    with open(path, "rb") as f:
        data = f.read()
    pos, idat = 8, b""
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    if depth != 8 or colour not in (0, 2, 4, 6):
        sys.exit("accuracy: %s: only 8-bit PNGs without a palette are read" % path)
    channels = {0: 1, 2: 3, 4: 2, 6: 4}[colour]
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, previous = [], bytearray(stride)
    for y in range(height):
        kind = raw[y * (stride + 1)]
        row = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        if kind == 1:
            for i in range(channels, stride):
                row[i] = (row[i] + row[i - channels]) & 255
        elif kind == 2:
            for i in range(stride):
                row[i] = (row[i] + previous[i]) & 255
        elif kind == 3:
            for i in range(stride):
                left = row[i - channels] if i >= channels else 0
                row[i] = (row[i] + ((left + previous[i]) >> 1)) & 255
        elif kind == 4:
            for i in range(stride):
                a = row[i - channels] if i >= channels else 0
                b = previous[i]
                c = previous[i - channels] if i >= channels else 0
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                row[i] = (row[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(row)
        previous = row
    return width, height, channels, rows


def point_flags(path):
    """Per pixel, top row first: whether the PFM of world points has a point there."""
    with open(path, "rb") as f:
        data = f.read()
    header = data.split(b"\n", 3)
    width, height = map(int, header[1].split())
    scale = float(header[2])
    values = struct.unpack(("<" if scale < 0 else ">") + "%df" % (width * height * 3),
                           header[3][:width * height * 12])
    flags = [values[3 * i] == values[3 * i] for i in range(width * height)]
    # PFM rows run from the bottom of the image up.
    return [flag for y in reversed(range(height)) for flag in flags[y * width:(y + 1) * width]]


def mask_pixels(path):
    """The indices (top row first) of the pixels whose red is >= 128, as compare's mask."""
    width, height, channels, rows = read_png(path)
    return [y * width + x for y in range(height) for x in range(width)
            if rows[y][x * channels] >= 128]


def scene_args(scene):
    return [os.path.join(ROOT, scene)] if scene else []


def finite(x):
    return x is not None and x == x and x not in (float("inf"), float("-inf"))


def fmt(x, decimals=2):
    if x is None:
        return "n/a"
    if x == float("inf"):
        return "inf"
    return "%.*f" % (decimals, x)


def psnr_of(r):
    """The masked PSNR, inf for identical images (null in the JSON)."""
    m = r["masked"]
    if m["psnr"] is None:
        return float("inf") if m["mse"] == 0 else None
    return m["psnr"]


def meets(r, kind):
    return not failures(r, kind)


def failures(r, kind):
    """Which aims a result misses, in words: '' when it meets both."""
    out = []
    psnr = psnr_of(r)
    aim = AIM_PSNR_MIRROR if kind == "mirror" else AIM_PSNR
    if psnr is None or psnr <= aim:
        out.append("PSNR")
    geo = r["points"]["mean"]
    if geo is not None and geo > AIM_GEOMETRY:
        out.append("geometry")
    p = r["points"]
    if p["missing"] + p["unmatched"] > AIM_HOLES * p["truthPixels"]:
        out.append("holes")
    if r["blackHoles"] > AIM_BLACK_HOLES:
        out.append("black")
    return ", ".join(out)


def lit_in_mask(reference, mask):
    """(the masked pixels where the reference is lit, top row first, as (x, y); the mask's
    size): what black_holes measures against, read once a view."""
    width, height, rc, ref = read_png(reference)
    _, _, mc, masked = read_png(mask)
    inside, lit = 0, []
    for y in range(height):
        for x in range(width):
            if masked[y][x * mc] >= 128:
                inside += 1
                if max(ref[y][x * rc:x * rc + 3]) > LIT_CODE:
                    lit.append((x, y))
    return lit, inside


def black_holes(lit, inside, drawn, code=BLACK_CODE):
    """The share of the mask drawn black (largest channel <= code) where the reference is lit
    (issue 10's black holes), from lit_in_mask's pixels and count."""
    _, _, dc, out = read_png(drawn)
    holes = sum(1 for x, y in lit if max(out[y][x * dc:x * dc + 3]) <= code)
    return holes / inside if inside else 0.0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--vitrum", default="build/apps/vitrum/vitrum")
    parser.add_argument("--size", default="480x270")
    parser.add_argument("--out", default="docs/accuracy", help="the figures' folder")
    parser.add_argument("--doc", default="docs/ACCURACY.md")
    parser.add_argument("--work", default="build/accuracy",
                        help="every image, mask, point file and JSON (not committed)")
    parser.add_argument("--max-depth", type=int, default=6,
                        help="for both the rasterizer and the tracer (the rasterizer's default)")
    parser.add_argument("--search", type=int, default=16, help="compare --search, pixels")
    parser.add_argument("--jobs", type=int, default=2, help="renders at once")
    parser.add_argument("--check-res", type=int, default=512,
                        help="also draw the default mode at this portal resolution (0: skip)")
    parser.add_argument("--views", default="", help="comma-separated view names (default all)")
    args = parser.parse_args()

    started = time.time()
    os.chdir(ROOT)
    vitrum = os.path.abspath(args.vitrum)
    if not os.access(vitrum, os.X_OK):
        sys.exit("accuracy: no vitrum at %s (build it: cmake --build build --target vitrum)"
                 % vitrum)
    work = os.path.abspath(args.work)
    os.makedirs(work, exist_ok=True)
    views = VIEWS
    if args.views:
        wanted = args.views.split(",")
        views = [v for v in VIEWS if v[0] in wanted]
        if len(views) != len(wanted):
            sys.exit("accuracy: --views: unknown view among %s" % args.views)

    # The modes this binary accepts, and its default one.
    probe = os.path.join(work, "probe.png")
    modes = [m for m in MODES if run([vitrum, "render", "--refraction", m, "--size", "8x8",
                                      "--frames", "1", "--out", probe], check=False)[0] == 0]
    skipped = [m for m in MODES if m not in modes]
    help_text = run([vitrum, "render", "--help"])[1]
    default_mode = "paper"
    for line in help_text.splitlines():
        if "--refraction" in line and "=" in line:
            default_mode = line.split("=", 1)[1].split()[0]
    if default_mode not in modes:
        sys.exit("accuracy: the default mode %s is not among %s" % (default_mode, modes))
    gl = run([vitrum, "info", "--gl"])[1]
    renderer = next((l.split(":", 1)[1].strip() for l in gl.splitlines()
                     if l.startswith("renderer:")), "?")
    version = next((l.split(":", 1)[1].strip() for l in gl.splitlines()
                    if l.startswith("version:")), "?")
    has_glass = {}
    for name, scene, camera, kind, _ in views:
        info = run([vitrum, "info"] + scene_args(scene))[1]
        has_glass[name] = " 0 glass)" not in info
    print("accuracy: %d views, modes %s (default %s)%s, mappings %s, %s, depth %d, on %s"
          % (len(views), ", ".join(modes), default_mode,
             "; not in this binary: " + ", ".join(skipped) if skipped else "",
             ", ".join(MAPPINGS), args.size, args.max_depth, renderer), file=sys.stderr)

    common = ["--size", args.size, "--max-depth", str(args.max_depth)]

    def base(name):
        return os.path.join(work, name)

    # 1. The references.
    truth_points = {}  # view name -> the masked pixels where the reference has a point
    truth_lit = {}  # view name -> lit_in_mask of its reference

    def trace(view):
        name, scene, camera, _, _ = view
        run([vitrum, "trace"] + scene_args(scene) + camera + common +
            ["--spp", "1", "--threads", "1", "--out", base(name + "-trace.png"),
             "--mask-out", base(name + "-trace-mask.png"),
             "--points-out", base(name + "-trace.pfm")])
        flags = point_flags(base(name + "-trace.pfm"))
        truth_points[name] = [i for i in mask_pixels(base(name + "-trace-mask.png")) if flags[i]]
        truth_lit[name] = lit_in_mask(base(name + "-trace.png"), base(name + "-trace-mask.png"))
        return name

    # 2. Every mode x mapping, each compared as soon as it is drawn. Views without glass are
    # drawn in the default mode only: the refraction mode cannot change them.
    def render(job):
        (name, scene, camera, _, _), mode, mapping, res = job
        stem = base("%s-%s-%s%s" % (name, mode, mapping.replace(":", ""),
                                    "-res%d" % res if res else ""))
        drawn = run([vitrum, "render"] + scene_args(scene) + camera + common +
                    (["--portal-res", str(res)] if res else []) +
                    ["--refraction", mode, "--mapping", mapping, "--frames", "1",
                     "--out", stem + ".png", "--mask-out", stem + "-mask.png",
                     "--points-out", stem + ".pfm"])[1]
        views_line = [l.split()[0] for l in drawn.splitlines() if l.strip().endswith(")")
                      and " views (" in l]
        out = run([vitrum, "compare", base(name + "-trace.png"), stem + ".png",
                   "--mask", base(name + "-trace-mask.png"), "--diff", stem + "-diff.png",
                   "--json", "--points", stem + ".pfm", base(name + "-trace.pfm"),
                   "--search", str(args.search)])[1]
        result = json.loads(out)
        # compare measures the pixels where the drawn image has a point; count those where it
        # has none but the reference has one (a path the rasterizer stopped: drawn black).
        flags = point_flags(stem + ".pfm")
        result["points"]["missing"] = sum(1 for i in truth_points[name] if not flags[i])
        result["points"]["truthPixels"] = len(truth_points[name])
        result["views"] = int(views_line[0]) if views_line else None
        result["blackHoles"] = black_holes(*truth_lit[name], stem + ".png")
        result["nearBlack"] = black_holes(*truth_lit[name], stem + ".png", NEAR_BLACK_CODE)
        return job, result

    # Last, the default mode with larger portal images, to tell the method's error from the
    # resampling of the adaptive portal images.
    jobs = [(view, mode, mapping, 0) for view in views
            for mode in (modes if has_glass[view[0]] else [default_mode])
            for mapping in MAPPINGS]
    if args.check_res:
        jobs += [(view, default_mode, "projective", args.check_res) for view in views]
    results = {}  # (view name, mode, mapping) -> compare JSON
    res_results = {}  # view name -> compare JSON at --check-res
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        for done, name in enumerate(pool.map(trace, views), 1):
            print("accuracy: [trace %d/%d] %s" % (done, len(views), name), file=sys.stderr)
        futures = [pool.submit(render, job) for job in jobs]
        for done, future in enumerate(concurrent.futures.as_completed(futures), 1):
            (view, mode, mapping, res), r = future.result()
            if res:
                res_results[view[0]] = r
            else:
                results[(view[0], mode, mapping)] = r
            print("accuracy: [%d/%d] %-14s %-14s %-10s PSNR %6s dB  geometry %6s px  %.0f s"
                  % (done, len(jobs), view[0], mode,
                     mapping + (" %d^2" % res if res else ""), fmt(psnr_of(r)),
                     fmt(r["points"]["mean"]), time.time() - started), file=sys.stderr)
    for view in views:
        if not has_glass[view[0]]:
            for mode in modes:
                for mapping in MAPPINGS:
                    results[(view[0], mode, mapping)] = results[(view[0], default_mode, mapping)]
    with open(base("results.json"), "w") as f:
        json.dump({"results": {"%s|%s|%s" % k: v for k, v in sorted(results.items())},
                   "check_res": res_results}, f, indent=1)

    # 3. The figures: the reference, the default mode and its heat map, and the paper's mode
    # (or, when the default is the paper's, the mode nearest the truth) with its heat map.
    figures = os.path.abspath(args.out)
    if os.path.isdir(figures):
        shutil.rmtree(figures)
    os.makedirs(figures)

    def best_mode(name, among):
        def key(mode):
            r = results[(name, mode, "projective")]
            geo = r["points"]["mean"]
            psnr = psnr_of(r)
            return (geo if geo is not None else float("inf"),
                    -(psnr if psnr is not None else -1e9))
        return min(among, key=key)

    figure_files = {}
    for name, scene, camera, kind, _ in views:
        shown = [default_mode]
        if has_glass[name]:
            other = "paper" if default_mode != "paper" and "paper" in modes else \
                best_mode(name, [m for m in modes if m != default_mode])
            shown.append(other)
        files = [("reference (trace)", name + "-trace.png")]
        for mode in shown:
            stem = "%s-%s-projective" % (name, mode)
            files.append(("%s%s" % (mode, " (default)" if mode == default_mode else ""),
                          stem + ".png"))
            files.append(("%s heat map" % mode, stem + "-diff.png"))
        for _, file in files:
            shutil.copyfile(base(file), os.path.join(figures, file))
        figure_files[name] = files
    figure_bytes = sum(os.path.getsize(os.path.join(figures, f)) for f in os.listdir(figures))

    # 4. The report.
    elapsed = time.time() - started
    doc_dir = os.path.dirname(os.path.abspath(args.doc))
    rel = os.path.relpath(figures, doc_dir)
    command = "python3 bench/accuracy.py" + "".join(
        " %s %s" % (flag, shlex.quote(str(value))) for flag, value in
        (("--vitrum", args.vitrum), ("--size", args.size), ("--out", args.out),
         ("--max-depth", args.max_depth), ("--search", args.search), ("--jobs", args.jobs))
        if value != parser.get_default(flag.lstrip("-").replace("-", "_")))
    try:
        commit = run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], check=False)[1].strip()
    except OSError:
        commit = ""
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next((l.split(":", 1)[1].strip() for l in f if l.startswith("model name")), cpu)
    except OSError:
        pass

    lines = []
    w = lines.append
    w("# Accuracy: every refraction mode and mapping against the ray-traced reference")
    w("")
    w("Written by `%s` (%s; do not edit by hand: rerun it)." % (command, "bench/accuracy.py"))
    w("")
    w("- date: %s; run time %.0f s with %d job(s)" % (
        datetime.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z"), elapsed, args.jobs))
    w("- machine: %s, %d cores, %s %s; vitrum %s" % (cpu, os.cpu_count() or 0, platform.system(),
                                                      platform.release(), commit or "?"))
    w("- GL renderer: %s (OpenGL %s)" % (renderer, version))
    w("- images %s; reference `vitrum trace --spp 1` (one ray through each pixel's centre, "
      "the rasterizer's pixel centres, so that neither image is anti-aliased and both sample "
      "the same points; more rays a pixel would blur the reference's edges and texture where "
      "the rasterizer's are sharp); `--max-depth %d` for both the tracer and the rasterizer "
      "(the rasterizer's default; the tracer's own is 16): a path that stops sees black in "
      "both, so with the same bound both stop the same paths and the comparison measures the "
      "method, not the depth limit; adaptive portal images (the default: 2 texels a "
      "final-image pixel along each axis); `compare --search %d`."
      % (args.size, args.max_depth, args.search))
    w("- refraction modes: %s (default: **%s**)%s; mappings: %s."
      % (", ".join(modes), default_mode,
         "; not in this binary, skipped: " + ", ".join(skipped) if skipped else "",
         ", ".join(MAPPINGS)))
    w("- aims: the default mode within %.0f px mean geometric error and above %.0f dB masked "
      "PSNR on every view; views of mirrors above %.0f dB. \"meets aim\" applies the same "
      "test to every row, and one more: the mean geometric error covers only the points it "
      "matched, so a row whose *missing* (masked pixels where the reference shows a surface "
      "and the rasterizer drew none: a path it stopped, black) plus *unmatched* points exceed "
      "%.0f%% of the reference's masked points fails on \"holes\"; a row with more than "
      "%.0f%% of the mask in *black holes* (drawn black, largest channel <= %d of 255, where "
      "the reference is not, largest channel > %d) fails on \"black\". *Near black* counts "
      "the same with drawn pixels up to %d of 255 (glass drawn over a black portal image keeps "
      "its tint); it is shown, not held to the aim."
      % (AIM_GEOMETRY, AIM_PSNR, AIM_PSNR_MIRROR, 100 * AIM_HOLES, 100 * AIM_BLACK_HOLES,
         BLACK_CODE, LIT_CODE, NEAR_BLACK_CODE))
    w("")

    # The summary.
    summary = []
    s = summary.append
    s("## Summary")
    s("")
    s("Each mode with projective mapping, across the %d views (worst and median):" % len(views))
    s("")
    s("| mode | PSNR worst | PSNR median | SSIM worst | geometry mean px, worst | "
      "median | views meeting the aims |")
    s("|---|---|---|---|---|---|---|")
    for mode in modes:
        rs = [(results[(v[0], mode, "projective")], v[3]) for v in views]
        psnrs = [psnr_of(r) for r, _ in rs if psnr_of(r) is not None]
        ssims = [r["masked"]["ssim"] for r, _ in rs if r["masked"]["ssim"] is not None]
        geos = [r["points"]["mean"] for r, _ in rs if r["points"]["mean"] is not None]
        ok = sum(meets(r, k) for r, k in rs)
        s("| %s%s | %s | %s | %s | %s | %s | %d of %d |" % (
            mode, " (default)" if mode == default_mode else "",
            fmt(min(psnrs)) if psnrs else "n/a", fmt(statistics.median(psnrs)) if psnrs else "n/a",
            fmt(min(ssims), 3) if ssims else "n/a",
            fmt(max(geos)) if geos else "n/a", fmt(statistics.median(geos)) if geos else "n/a",
            ok, len(rs)))
    s("")
    s("The default mode (%s) with each mapping:" % default_mode)
    s("")
    s("| mapping | PSNR worst | PSNR median | geometry mean px, worst | median | "
      "views meeting the aims |")
    s("|---|---|---|---|---|---|")
    for mapping in MAPPINGS:
        rs = [(results[(v[0], default_mode, mapping)], v[3]) for v in views]
        psnrs = [psnr_of(r) for r, _ in rs if psnr_of(r) is not None]
        geos = [r["points"]["mean"] for r, _ in rs if r["points"]["mean"] is not None]
        s("| %s | %s | %s | %s | %s | %d of %d |" % (
            mapping, fmt(min(psnrs)), fmt(statistics.median(psnrs)), fmt(max(geos)),
            fmt(statistics.median(geos)), sum(meets(r, k) for r, k in rs), len(rs)))
    s("")
    s("Per view, projective mapping: the default mode against the aims, and the mode nearest "
      "the truth (least mean geometric error):")
    s("")
    s("| view | %s PSNR | %s geometry px | %s black holes | near black | %s meets aim | "
      "best mode | its PSNR | its geometry px |"
      % (default_mode, default_mode, default_mode, default_mode))
    s("|---|---|---|---|---|---|---|---|---|")
    for name, _, _, kind, _ in views:
        r = results[(name, default_mode, "projective")]
        best = best_mode(name, modes) if has_glass[name] else "(no glass: all equal)"
        b = results[(name, best if has_glass[name] else default_mode, "projective")]
        miss = failures(r, kind)
        s("| %s | %s | %s | %s %% | %s %% | %s | %s | %s | %s |" % (
            name, fmt(psnr_of(r)), fmt(r["points"]["mean"]), fmt(100 * r["blackHoles"]),
            fmt(100 * r["nearBlack"]), "yes" if not miss else "**no** (%s)" % miss, best,
            fmt(psnr_of(b)),
            fmt(b["points"]["mean"])))
    s("")
    if res_results:
        s("The default mode, projective, with adaptive portal images (the default, as "
          "everywhere else here) and with every portal image %d^2: what the portal images' "
          "resolution costs, apart from the method:" % args.check_res)
        s("")
        s("| view | PSNR adaptive | PSNR %d^2 | geometry px adaptive | geometry px %d^2 | "
          "meets aim at %d^2 |" % (args.check_res, args.check_res, args.check_res))
        s("|---|---|---|---|---|---|")
        for name, _, _, kind, _ in views:
            r = results[(name, default_mode, "projective")]
            h = res_results[name]
            miss = failures(h, kind)
            s("| %s | %s | %s | %s | %s | %s |" % (
                name, fmt(psnr_of(r)), fmt(psnr_of(h)), fmt(r["points"]["mean"]),
                fmt(h["points"]["mean"]), "yes" if not miss else "no (%s)" % miss))
        s("")
    lines += summary

    # Where each mode fails, from the numbers.
    w("## Where each mode misses the aims (projective mapping)")
    w("")
    for mode in modes:
        missed = []
        for name, _, _, kind, _ in views:
            r = results[(name, mode, "projective")]
            miss = failures(r, kind)
            if miss:
                missed.append("%s (%s: %s dB, %s px)" % (name, miss, fmt(psnr_of(r)),
                                                        fmt(r["points"]["mean"])))
        w("- **%s**: %s." % (mode, "meets both aims on every view" if not missed else
                             "misses on %d of %d views: %s" % (len(missed), len(views),
                                                               "; ".join(missed))))
    w("")
    w(READING)

    # Per view.
    w("## Per view")
    w("")
    for name, scene, camera, kind, what in views:
        w("### %s" % name)
        w("")
        views_drawn = results[(name, default_mode, "projective")].get("views")
        w("%s: `vitrum render %s%s` (aim: %.0f dB; %s views a frame in the default mode%s%s)." % (
            what[0].upper() + what[1:], (scene + " ") if scene else "", shlex.join(camera),
            AIM_PSNR_MIRROR if kind == "mirror" else AIM_PSNR,
            "?" if views_drawn is None else str(views_drawn),
            ", the --max-views budget reached" if views_drawn and views_drawn > 128 else "",
            "" if has_glass[name] else "; no glass, so it was drawn in the default mode only "
            "and every mode's rows are that one's"))
        w("")
        files = figure_files[name]
        w("| " + " | ".join(label for label, _ in files) + " |")
        w("|" + "---|" * len(files))
        w("| " + " | ".join("![%s %s](%s/%s)" % (name, label, rel, f) for label, f in files)
          + " |")
        w("")
        w("| mode | mapping | PSNR dB | SSIM | geometry mean px | p95 | max | unmatched "
          "| missing | black holes | meets aim |")
        w("|---|---|---|---|---|---|---|---|---|---|---|")
        for mode in (modes if has_glass[name] else [default_mode]):
            for mapping in MAPPINGS:
                r = results[(name, mode, mapping)]
                p = r["points"]
                miss = failures(r, kind)
                w("| %s | %s | %s | %s | %s | %s | %s | %d of %d | %d of %d | %s %% | %s |" % (
                    mode, mapping, fmt(psnr_of(r)), fmt(r["masked"]["ssim"], 3),
                    fmt(p["mean"]), fmt(p["p95"]), fmt(p["max"], 1), p["unmatched"],
                    p["measured"] + p["unmatched"], p["missing"], p["truthPixels"],
                    fmt(100 * r["blackHoles"]), "yes" if not miss else "no (%s)" % miss))
        w("")
    w("Figures: %d PNGs, %.1f MB, in `%s`." % (len(os.listdir(figures)), figure_bytes / 1e6,
                                                os.path.relpath(figures, ROOT)))
    w("")
    os.makedirs(doc_dir, exist_ok=True)
    with open(args.doc, "w") as f:
        f.write("\n".join(lines))
    print("\n".join(summary))
    print("accuracy: %s and %d figures (%.1f MB) in %s written in %.0f s" % (
        args.doc, len(os.listdir(figures)), figure_bytes / 1e6, os.path.relpath(figures, ROOT),
        time.time() - started))


if __name__ == "__main__":
    main()
