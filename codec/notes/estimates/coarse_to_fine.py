#!/usr/bin/env python3
# Coarse to fine: each new vertex coded at creation without its k low bits (parallelogram
# prediction from the neighbours' current positions, x/y/z), the k fine bits once every
# triangle around it is decoded, conditioned on the centroid of its neighbours' current
# positions (coarse or already refined). Static (conditional) entropies, bits a vertex, for
# k = 0 (today's single parallelogram) to 3. Usage: coarse_to_fine.py MESH.obj.
# Decision in ../mixed-method.md.
import sys, math, collections
from collections import deque
def load(path):
    V=[];F=[]
    for line in open(path):
        if line.startswith('v '): V.append(tuple(float(x) for x in line.split()[1:4]))
        elif line.startswith('f '):
            idx=[int(t.split('/')[0]) for t in line.split()[1:]]
            idx=[i-1 if i>0 else len(V)+i for i in idx]
            for k in range(1,len(idx)-1): F.append((idx[0],idx[k],idx[k+1]))
    return V,F
def H(vals):
    c=collections.Counter(vals); n=len(vals)
    return -sum(k/n*math.log2(k/n) for k in c.values())*n
V,F=load(sys.argv[1]); bits=12
lo=[min(v[i] for v in V) for i in range(3)]; ext=max(max(v[i] for v in V)-lo[i] for i in range(3))
step=ext/((1<<bits)-1)
Q=[tuple(round((v[i]-lo[i])/step) for i in range(3)) for v in V]
E=collections.defaultdict(list); vt=collections.defaultdict(list)
for t,f in enumerate(F):
    for k in range(3): E[frozenset((f[k],f[(k+1)%3]))].append(t)
    for v in f: vt[v].append(t)
nb=collections.defaultdict(set)
for f in F:
    for v in f: nb[v].update(f)
for v in nb: nb[v].discard(v)
def run(K):
    seen=[False]*len(F); cur={}; known=[False]*len(V)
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
    for s in range(len(F)):
        if seen[s]: continue
        seen[s]=True
        for v in F[s]:
            if not known[v]: known[v]=True; cur[v]=Q[v]
        dq=deque([s]); tri_done(s)
        while dq:
            t=dq.popleft(); f=F[t]
            for k in range(3):
                a,b,c=f[k],f[(k+1)%3],f[(k+2)%3]
                for u in E[frozenset((a,b))]:
                    if seen[u]: continue
                    seen[u]=True; dq.append(u)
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
