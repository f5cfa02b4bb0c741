#!/usr/bin/env python3
# The ring oracle: how well a vertex's position is predicted when EVERY neighbour is known
# exactly (a bound for any scheme that refines a position once its ring is decoded), against
# the single parallelogram across the gate a breadth-first front would use. Static entropies
# (one histogram a component, no contexts) of the residuals in the gate triangle's frame, on
# the 12-bit grid. Usage: ring_oracle.py MESH.obj [BITS]. Decision in ../mixed-method.md.
import sys, math, collections
from mesh_estimates import load_obj, quantize, entropy as H, edge_triangles, breadth_first
def sub(a,b): return [a[i]-b[i] for i in range(3)]
def cross(u,v): return [u[1]*v[2]-u[2]*v[1],u[2]*v[0]-u[0]*v[2],u[0]*v[1]-u[1]*v[0]]
def dot(u,v): return sum(u[i]*v[i] for i in range(3))
def norm(u):
    l=math.sqrt(dot(u,u)); return [x/l for x in u] if l>0 else [0,0,1]
def frame(a,b,c):
    n=norm(cross(sub(b,a),sub(c,a))); t=norm(sub(b,a)); s=cross(n,t); return n,t,s
def comps(r,fr): return [round(dot(r,ax)) for ax in fr]
V,F=load_obj(sys.argv[1])
Q=quantize(V, int(sys.argv[2]) if len(sys.argv)>2 else 12)
E=edge_triangles(F)
# the breadth-first front: each vertex first reached across a gate (a, b) of triangle (a, b, c)
done=[False]*len(V); order=[]; gate={}
for ev in breadth_first(F, E):
    if ev[0]=='seed':
        for v in F[ev[1]]: done[v]=True
        continue
    _,u,a,b,c=ev
    w=[x for x in F[u] if x!=a and x!=b]
    if w and not done[w[0]]:
        done[w[0]]=True; order.append(w[0]); gate[w[0]]=(a,b,c)
# residuals
R1=[[],[],[]]; R2=[[],[],[]]; R3=[[],[],[]]
vt=collections.defaultdict(list)
for t,f in enumerate(F):
    for v in f: vt[v].append(t)
nring=[]
for w in order:
    a,b,c=gate[w]; pa,pb,pc=Q[a],Q[b],Q[c]
    fr=frame(pa,pb,pc)
    pred=[pa[i]+pb[i]-pc[i] for i in range(3)]
    r=comps(sub(Q[w],pred),fr)
    for i in range(3): R1[i].append(r[i])
    # full ring multi-parallelogram
    preds=[]
    for t in vt[w]:
        f=F[t]; k=f.index(w); x,y=f[(k+1)%3],f[(k+2)%3]
        for u in E[frozenset((x,y))]:
            if u==t: continue
            z=[q for q in F[u] if q!=x and q!=y]
            if z: preds.append([Q[x][i]+Q[y][i]-Q[z[0]][i] for i in range(3)])
    nring.append(len(preds))
    if preds:
        avg=[sum(p[i] for p in preds)/len(preds) for i in range(3)]
        r=comps(sub(Q[w],avg),fr)
        for i in range(3): R2[i].append(r[i])
    # one-ring centroid
    nb=set()
    for t in vt[w]: nb.update(F[t])
    nb.discard(w)
    cen=[sum(Q[q][i] for q in nb)/len(nb) for i in range(3)]
    r=comps(sub(Q[w],cen),fr)
    for i in range(3): R3[i].append(r[i])
n=len(order)
print(f"{sys.argv[1].split('/')[-1]}: {len(V)} verts, {n} front-created, mean ring parallelograms {sum(nring)/n:.1f}")
for name,R in (("single parallelogram",R1),("full-ring multi-parallelogram",R2),("ring centroid",R3)):
    h=[H(R[i]) for i in range(3)]
    print(f"  {name:32s} normal {h[0]:.2f} along {h[1]:.2f} across {h[2]:.2f} total {sum(h):.2f}")
