"""The (k, l) = (3, 3) pebble game on a multigraph of sites and bonds (compiled, numba).

Each disc (site) carries k = 3 pebbles: 2 translations and 1 rotation.  Bonds are
inserted one after the other; a bond is *independent* when l + 1 = 4 pebbles can be
gathered on its two sites (it is then covered by one of them and directed away from
the covering site), otherwise *redundant*.  A pebble is moved by depth-first search
along directed bonds and reversal of the path found.  Out-degree + free pebbles = 3 at
every site, so each site has at most 3 outgoing bonds: the directed graph lives in
fixed (N, 3) arrays and every search is iterative (no recursion limit at 10^6 sites).

Over-constrained sites: every site visited by the failed searches of a redundant bond
(from both of its ends: the whole rigid region it stresses, not only the last path).

Rigid clusters (the Methods' procedure): for a bond (a, b) whose sites belong to no
cluster yet, gather l = 3 pebbles on a and b and pin them (at least one on each: a
single contact is floppy, so a region tight with a alone must not count); a neighbour
w of the growing cluster is rigid with it when no free pebble can be reached from w
(then every site of that failed search is rigid too), floppy otherwise.  For l <= k
rigid clusters are vertex-disjoint (a disc shared by two rigid bodies transmits
rotation and makes them one); a two-disc "cluster" has 2 bonds < 3 and is floppy.
"""

import time
from dataclasses import dataclass

import numpy as np
from numba import njit

K = 3
L = 3


@njit(cache=True)
def _find(rep, x):
    """Union-find root with path halving."""
    while rep[x] != x:
        rep[x] = rep[rep[x]]
        x = rep[x]
    return x


@njit(cache=True)
def _search(root, mark, out, pebbles, stamp, parent, parent_slot, stack, trail, base, rep, pin):
    """DFS from body ``root`` along out-bonds for a body with a free pebble.

    Bodies with ``stamp == mark`` count as visited (the caller stamps pinned bodies
    first).  Visited bodies are appended to ``trail`` from ``base``.  Returns (body with
    a free pebble or -1, number of trail entries written).  ``pin``: pebbles that do not
    count as free (the l pinned pebbles of the cluster search; zero during the game).
    """
    top = 0
    stack[0] = root
    stamp[root] = mark
    parent[root] = -1
    trail[base] = root
    n = 1
    while top >= 0:
        s = stack[top]
        top -= 1
        for slot in range(K):
            if out[s, slot] < 0:
                continue
            t = _find(rep, out[s, slot])
            if stamp[t] == mark:
                continue
            stamp[t] = mark
            parent[t] = s
            parent_slot[t] = slot
            trail[base + n] = t
            n += 1
            if pebbles[t] > pin[t]:
                return t, n
            top += 1
            stack[top] = t
    return -1, n


@njit(cache=True)
def _reverse_path(found, out, out_bond, pebbles, parent, parent_slot):
    """Move a free pebble from ``found`` to the search root by reversing the path."""
    t = found
    pebbles[found] -= 1
    while parent[t] >= 0:
        s = parent[t]
        slot = parent_slot[t]
        bond = out_bond[s, slot]
        out[s, slot] = -1                     # s -> t becomes t -> s
        out_bond[s, slot] = -1
        for q in range(K):
            if out[t, q] < 0:
                out[t, q] = s
                out_bond[t, q] = bond
                break
        t = s
    pebbles[t] += 1


@njit(cache=True)
def _gather(u, v, need, g, rep, pin):
    """Bring free pebbles onto bodies u and v until they hold ``need`` together.

    Returns the number of trail entries of the two final failed searches (0 on success).
    """
    out, out_bond, pebbles, stamp, parent, parent_slot, stack, trail, counter = g
    while pebbles[u] + pebbles[v] < need:
        counter[0] += 1
        stamp[v] = counter[0]
        f, n_u = _search(u, counter[0], out, pebbles, stamp, parent, parent_slot, stack, trail, 0, rep, pin)
        if f >= 0:
            _reverse_path(f, out, out_bond, pebbles, parent, parent_slot)
            continue
        counter[0] += 1
        stamp[u] = counter[0]
        f, n_v = _search(v, counter[0], out, pebbles, stamp, parent, parent_slot, stack, trail, n_u, rep, pin)
        if f >= 0:
            _reverse_path(f, out, out_bond, pebbles, parent, parent_slot)
            continue
        return n_u + n_v
    return 0


def _state(n_sites):
    return (-np.ones((n_sites, K), np.int64), -np.ones((n_sites, K), np.int64),
            np.full(n_sites, K, np.int64), np.zeros(n_sites, np.int64),
            np.zeros(n_sites, np.int64), np.zeros(n_sites, np.int64),
            np.zeros(n_sites + 1, np.int64), np.zeros(2 * n_sites + 2, np.int64),
            np.zeros(1, np.int64))


@njit(cache=True)
def _play(bonds, g, rep, pin):
    """Insert every bond.  A failed search's region is rigid with exactly l = 3 pebbles
    on the bond's two bodies and no out-bond leaving it: it is contracted into one body
    (a rigid set of bodies acts as one body in the (3,3) game), so later searches cross
    it in one step and a later bond inside it is redundant at once (its circuit lies in
    that rigid region, already marked over-constrained)."""
    out, out_bond, pebbles, stamp, parent, parent_slot, stack, trail, counter = g
    n_sites = pebbles.shape[0]
    independent = np.zeros(bonds.shape[0], np.bool_)
    overconstrained = np.zeros(n_sites, np.bool_)
    for e in range(bonds.shape[0]):
        u = _find(rep, bonds[e, 0])
        v = _find(rep, bonds[e, 1])
        if u == v:
            continue                          # inside one rigid body: redundant
        failed = _gather(u, v, L + 1, g, rep, pin)
        if failed == 0:
            s, t = (u, v) if pebbles[u] > 0 else (v, u)
            for q in range(K):
                if out[s, q] < 0:
                    out[s, q] = t
                    out_bond[s, q] = e
                    break
            pebbles[s] -= 1
            independent[e] = True
            continue
        total = pebbles[u] + pebbles[v]
        for m in range(failed):
            b = trail[m]
            overconstrained[b] = True         # bodies: members are marked at the end
            if b != u:
                rep[b] = u
            for q in range(K):                # its out-bonds all stay inside the region
                out[b, q] = -1
                out_bond[b, q] = -1
            pebbles[b] = 0
        pebbles[u] = total
    for x in range(n_sites):                  # members of over-constrained bodies
        if overconstrained[_find(rep, x)]:
            overconstrained[x] = True
    return independent, overconstrained


@njit(cache=True)
def _clusters(bonds, independent, adj_ptr, adj_site, g, rep, member_ptr, members, pin):
    """Rigid clusters over bodies (see the module docstring)."""
    out, out_bond, pebbles, stamp, parent, parent_slot, stack, trail, counter = g
    n_sites = pebbles.shape[0]
    body_cluster = -np.ones(n_sites, np.int64)
    tested = np.zeros(n_sites, np.int64)       # == tag: body classified for this seed
    attempts = 0
    queue = np.zeros(n_sites, np.int64)        # sites of the growing cluster
    n_clusters = 0
    for e in range(bonds.shape[0]):
        a = _find(rep, bonds[e, 0])
        b = _find(rep, bonds[e, 1])
        if body_cluster[a] >= 0 or body_cluster[b] >= 0:
            continue
        if a != b:
            if _gather(a, b, L + 1, g, rep, pin) == 0:
                continue                       # a 4th pebble fits: the pair is floppy
            # now exactly l = 3 pebbles on a and b: the pair is rigid
        else:                                  # a bond inside a contracted rigid body
            while pebbles[a] < L:
                counter[0] += 1
                f, n = _search(a, counter[0], out, pebbles, stamp, parent, parent_slot, stack, trail, 0, rep, pin)
                _reverse_path(f, out, out_bond, pebbles, parent, parent_slot)
        if a != b:
            # each of a, b must hold a pinned pebble: then a closed search region (>= 3
            # pebbles in the (3,3) game) without a free pebble contains both a and b and
            # is tight, i.e. rigid with the bond; with all 3 pins on a it could be rigid
            # with a alone
            for x in (a, b):
                if pebbles[x] == 0:
                    counter[0] += 1
                    f, n = _search(x, counter[0], out, pebbles, stamp, parent, parent_slot, stack, trail, 0, rep, pin)
                    _reverse_path(f, out, out_bond, pebbles, parent, parent_slot)
            pin[a] = min(pebbles[a], L - 1)
            pin[b] = L - pin[a]
        else:
            pin[a] = L
        # pinned pebbles are not free; any further pebble on a, b is, and searches may
        # pass through a and b
        c = n_clusters
        attempts += 1
        tag = attempts                         # fresh per seed: discarded seeds leave marks
        tested[a] = tag
        tested[b] = tag
        n_sites_in = 0
        for k in range(1 if a == b else 2):
            body = a if k == 0 else b
            for p in range(member_ptr[body], member_ptr[body + 1]):
                queue[n_sites_in] = members[p]
                n_sites_in += 1
        head = 0
        while head < n_sites_in:
            x = queue[head]
            head += 1
            for p in range(adj_ptr[x], adj_ptr[x + 1]):
                w = _find(rep, adj_site[p])
                if tested[w] == tag or body_cluster[w] >= 0:
                    continue
                tested[w] = tag
                if pebbles[w] > pin[w]:
                    continue                   # floppy with respect to (a, b)
                counter[0] += 1
                f, n = _search(w, counter[0], out, pebbles, stamp, parent, parent_slot, stack, trail, 0, rep, pin)
                if f >= 0:
                    continue                   # a free pebble is reachable: floppy
                for m in range(n):             # the failed search: all rigid with (a, b)
                    s = trail[m]
                    if s != a and s != b and body_cluster[s] < 0 and (tested[s] != tag or s == w):
                        tested[s] = tag
                        for q in range(member_ptr[s], member_ptr[s + 1]):
                            queue[n_sites_in] = members[q]
                            n_sites_in += 1
        pin[a] = 0
        pin[b] = 0
        if n_sites_in >= 3:
            for m in range(n_sites_in):
                body_cluster[_find(rep, queue[m])] = c
            n_clusters += 1
    site_cluster = np.empty(n_sites, np.int64)
    for x in range(n_sites):
        site_cluster[x] = body_cluster[_find(rep, x)]
    return site_cluster, n_clusters


@dataclass
class PebbleGame:
    """Result of ``pebble_game``."""

    independent: np.ndarray       # (B,) bool per bond
    overconstrained: np.ndarray   # (N,) bool per site
    site_cluster: np.ndarray      # (N,) rigid cluster of each site, -1 floppy
    n_clusters: int
    free_pebbles: int
    timings: dict                 # seconds: game, clusters

    def __iter__(self):           # unpack as a tuple
        return iter((self.independent, self.overconstrained, self.site_cluster,
                     self.n_clusters, self.free_pebbles))


def pebble_game(n_sites, bonds):
    """Play the (3,3) game on ``bonds`` (B, 2) between ``n_sites`` sites; see PebbleGame."""
    bonds = np.ascontiguousarray(bonds, dtype=np.int64).reshape(-1, 2)
    if bonds.size and (bonds.min() < 0 or bonds.max() >= n_sites):
        raise ValueError("bond sites out of range")
    if np.any(bonds[:, 0] == bonds[:, 1]):
        raise ValueError("a bond joins a site to itself")
    t0 = time.perf_counter()
    g = _state(n_sites)
    rep = np.arange(n_sites, dtype=np.int64)
    pin = np.zeros(n_sites, np.int64)
    independent, overconstrained = _play(bonds, g, rep, pin)
    t1 = time.perf_counter()
    root = _roots(rep)
    member_order = np.argsort(root, kind="stable")
    member_ptr = np.zeros(n_sites + 1, np.int64)
    np.cumsum(np.bincount(root, minlength=n_sites), out=member_ptr[1:])
    # undirected adjacency (CSR) of all bonds, for the cluster search
    ends = np.concatenate([bonds[:, 0], bonds[:, 1]])
    other = np.concatenate([bonds[:, 1], bonds[:, 0]])
    order = np.argsort(ends, kind="stable")
    adj_ptr = np.zeros(n_sites + 1, np.int64)
    np.cumsum(np.bincount(ends, minlength=n_sites), out=adj_ptr[1:])
    site_cluster, n_clusters = _clusters(bonds, independent, adj_ptr, other[order], g, rep,
                                         member_ptr, member_order, pin)
    t2 = time.perf_counter()
    return PebbleGame(independent, overconstrained, site_cluster, int(n_clusters),
                      int(g[2].sum()), {"game": t1 - t0, "clusters": t2 - t1})


@njit(cache=True)
def _roots(rep):
    out = np.empty(rep.shape[0], np.int64)
    for x in range(rep.shape[0]):
        out[x] = _find(rep, x)
    return out
