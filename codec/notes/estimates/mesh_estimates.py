"""What the estimate scripts share: an OBJ reader (polygons as fans), the 12-bit grid, static
entropies, and the breadth-first front whose order they replay."""
import collections, math


def load_obj(path):
    """(vertices, triangles): the 'v' positions and the 'f' polygons as fans."""
    V, F = [], []
    for line in open(path):
        if line.startswith('v '):
            V.append(tuple(float(x) for x in line.split()[1:4]))
        elif line.startswith('f '):
            idx = [int(t.split('/')[0]) for t in line.split()[1:]]
            idx = [i - 1 if i > 0 else len(V) + i for i in idx]
            for k in range(1, len(idx) - 1):
                F.append((idx[0], idx[k], idx[k + 1]))
    return V, F


def quantize(V, bits=12):
    """Grid coordinates as gencode --bits quantises: step = largest side / (2^bits - 1)."""
    lo = [min(v[i] for v in V) for i in range(3)]
    ext = max(max(v[i] for v in V) - lo[i] for i in range(3))
    step = ext / ((1 << bits) - 1)
    return [tuple(round((v[i] - lo[i]) / step) for i in range(3)) for v in V]


def entropy(vals):
    """Static entropy of a list of symbols, bits a symbol."""
    c, n = collections.Counter(vals), len(vals)
    return -sum(k / n * math.log2(k / n) for k in c.values())


def edge_triangles(F):
    E = collections.defaultdict(list)
    for t, f in enumerate(F):
        for k in range(3):
            E[frozenset((f[k], f[(k + 1) % 3]))].append(t)
    return E


def breadth_first(F, E):
    """The front's events in order: ('seed', t) for the first triangle of a component, then
    ('attach', u, a, b, c) for each triangle u reached across edge (a, b) of a triangle whose
    third vertex is c."""
    seen = [False] * len(F)
    for s in range(len(F)):
        if seen[s]:
            continue
        seen[s] = True
        yield ('seed', s)
        dq = collections.deque([s])
        while dq:
            f = F[dq.popleft()]
            for k in range(3):
                a, b, c = f[k], f[(k + 1) % 3], f[(k + 2) % 3]
                for u in E[frozenset((a, b))]:
                    if seen[u]:
                        continue
                    seen[u] = True
                    dq.append(u)
                    yield ('attach', u, a, b, c)
