#!/usr/bin/env python3
# Coarse to fine: each new vertex coded at creation without its k low bits (parallelogram
# prediction from the neighbours' current positions, x/y/z), the k fine bits once every
# triangle around it is decoded, conditioned on the centroid of its neighbours' current
# positions (coarse or already refined). Static (conditional) entropies, bits a vertex, for
# k = 0 (today's single parallelogram) to 3. Usage: coarse_to_fine.py MESH.obj.
# Decision in ../mixed-method.md.
import sys, collections
from mesh_estimates import load_obj, quantize, entropy, edge_triangles, breadth_first
def H(vals): return entropy(vals)*len(vals)
V,F=load_obj(sys.argv[1])
Q=quantize(V, 12)
E=edge_triangles(F); vt=collections.defaultdict(list)
for t,f in enumerate(F):
    for v in f: vt[v].append(t)
nb=collections.defaultdict(set)
for f in F:
    for v in f: nb[v].update(f)
for v in nb: nb[v].discard(v)
def run(K):
    cur={}; known=[False]*len(V)
    left={v:len(vt[v]) for v in vt}; state={}  # v -> (base, fine true)
    coarse=[[],[],[]]; fine=[[],[],[]]; nvert=0
    def close(v):
        if v not in state: return
        base=state.pop(v)
        cen=[sum(cur[q][i] for q in nb[v])/len(nb[v]) for i in range(3)]
        for i in range(3):
            f=Q[v][i]-base[i]; pf=min(max(round(cen[i]-base[i]),0),(1<<K)-1)
            fine[i].append((f,round(max(min(cen[i]-base[i],(1<<K)+2),-3)*2)))
        cur[v]=Q[v]
    def tri_done(t):
        for v in F[t]:
            left[v]-=1
            if left[v]==0: close(v)
    for ev in breadth_first(F, E):
        if ev[0]=='seed':
            for v in F[ev[1]]:
                if not known[v]: known[v]=True; cur[v]=Q[v]
            tri_done(ev[1]); continue
        _,u,a,b,c=ev
        w=[x for x in F[u] if x!=a and x!=b]
        if w and not known[w[0]]:
            w=w[0]; known[w]=True; nvert+=1
            pred=[cur[a][i]+cur[b][i]-cur[c][i] for i in range(3)]
            r=[Q[w][i]-pred[i] for i in range(3)]
            rc=[x>>K for x in r]
            base=[pred[i]+(rc[i]<<K) for i in range(3)]
            for i in range(3): coarse[i].append(rc[i])
            if K>0:
                state[w]=base; cur[w]=tuple(base[i]+((1<<K)>>1) for i in range(3))
            else: cur[w]=Q[w]
        tri_done(u)
    for v in list(state): close(v)
    hc=sum(H(coarse[i]) for i in range(3)); hf=sum(H(fine[i])-H([p for _,p in fine[i]]) for i in range(3)) if K>0 else 0
    return nvert,hc,hf
name=sys.argv[1].split('/')[-1]
out=[]
for K in (0,1,2,3):
    n,hc,hf=run(K); out.append(f"k={K}: {(hc+hf)/n:.2f} ({hc/n:.2f}+{hf/n:.2f})")
print(name, ' | '.join(out))
