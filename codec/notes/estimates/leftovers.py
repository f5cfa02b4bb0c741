#!/usr/bin/env python3
# Where a mesh's unreferenced vertices lie: distance (grid steps, 12 bits) to the nearest
# vertex a triangle uses and to the nearest other unreferenced one (inf: none within 16-32
# steps), deciles. Usage: leftovers.py MESH.obj (stanford-bunny's 1,113). Decision in
# ../mixed-method.md.
import sys, math, collections
from mesh_estimates import load_obj, quantize
V,F=load_obj(sys.argv[1])
Q=quantize(V, 12)
used=set(i for f in F for i in f); left=[i for i in range(len(V)) if i not in used]
print(len(left), 'leftovers; index range', min(left), max(left))
# grid hash
cell=16; G=collections.defaultdict(list)
for i in used: G[tuple(c//cell for c in Q[i])].append(i)
L=collections.defaultdict(list)
for i in left: L[tuple(c//cell for c in Q[i])].append(i)
def nearest(p, grid, skip=None):
    best=1e18; c=tuple(x//cell for x in p)
    for dx in (-1,0,1):
        for dy in (-1,0,1):
            for dz in (-1,0,1):
                for j in grid.get((c[0]+dx,c[1]+dy,c[2]+dz),[]):
                    if j==skip: continue
                    d=sum((Q[j][k]-p[k])**2 for k in range(3)); best=min(best,d)
    return math.sqrt(best) if best<1e18 else float('inf')
du=sorted(nearest(Q[i],G) for i in left); dl=sorted(nearest(Q[i],L,i) for i in left)
q=lambda a:[round(a[int(len(a)*f)],1) for f in (0.1,0.25,0.5,0.75,0.9)]
print('nearest used vertex (grid steps) deciles', q(du))
print('nearest other leftover', q(dl))
# consecutive index gaps
gaps=collections.Counter(left[i+1]-left[i] for i in range(len(left)-1)); print('index gaps most common', gaps.most_common(5))
# distance between consecutive leftovers in index order
dc=sorted(math.sqrt(sum((Q[left[i+1]][k]-Q[left[i]][k])**2 for k in range(3))) for i in range(len(left)-1)); print('consecutive leftover distance', q(dc))
