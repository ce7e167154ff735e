"""What the quality stage could gain on the sample torus, and why its one-point moves do not.

Usage: /usr/bin/python3 Testing/Comparison/torus_rings.py [PASSES]

The sample torus (Data/make_samples.py: 48 x 24 cells, R = 1, r = 0.35) paired cell by cell has
isosceles trapezoids whose corners turn from 90 degrees by about atan(pi |sin v| / 48), at the
angle v around the tube. This prints (1) Gmsh's eta (angle-based, as tqGeometry.h computes it) of
those quads when the rings are moved as a whole to v = u - a sin 2u of the uniform angles u,
corners on the smooth torus: mean and worst; (2) a prototype of one-point compass moves (each
point in turn, 4 directions along the surface, steps 1/4 to 1/32 of the ring spacing, kept when
they lower the sum of the corners' squared turns over the point's 4 quads), with and without the
stage's rule that the worst quad around the point must not get worse: how many points each pass
moved. Not a test: it only prints figures (README, Known limits).
"""
import math
import sys

import numpy as np

NU, NV, R, r = 48, 24, 1.0, 0.35


def position(u, v):
    radius = R + r * math.cos(v)
    return np.array([radius * math.cos(u), radius * math.sin(u), r * math.sin(v)])


def turns(quad):
    """The four corners' turns from 90 degrees (degrees)."""
    out = []
    for k in range(4):
        a = quad[k - 1] - quad[k]
        b = quad[(k + 1) % 4] - quad[k]
        cosine = np.dot(a, b) / np.linalg.norm(a) / np.linalg.norm(b)
        out.append(abs(90.0 - math.degrees(math.acos(max(-1.0, min(1.0, cosine))))))
    return out


class Torus:
    def __init__(self, rings):
        self.U = np.tile((2 * math.pi * np.arange(NU) / NU)[:, None], (1, NV))
        self.V = np.tile(np.asarray(rings)[None, :], (NU, 1))
        self.P = np.zeros((NU, NV, 3))
        for i in range(NU):
            for j in range(NV):
                self.P[i, j] = position(self.U[i, j], self.V[i, j])

    def quad(self, i, j):
        i, j = i % NU, j % NV
        return [self.P[i, j], self.P[(i + 1) % NU, j], self.P[(i + 1) % NU, (j + 1) % NV],
                self.P[i, (j + 1) % NV]]

    def eta(self, i, j):
        return 1.0 - max(turns(self.quad(i, j))) / 90.0

    def etas(self):
        values = [self.eta(i, j) for i in range(NU) for j in range(NV)]
        return float(np.mean(values)), float(np.min(values))

    def around(self, i, j):
        faces = [(i, j), (i - 1, j), (i - 1, j - 1), (i, j - 1)]
        squared = sum(sum(t * t for t in turns(self.quad(a, b))) for a, b in faces)
        return squared, min(self.eta(a, b) for a, b in faces)


def compass_passes(passes, keep_worst):
    torus = Torus(2 * math.pi * np.arange(NV) / NV)
    spacing = 2 * math.pi / NV
    moved_per_pass = []
    for _ in range(passes):
        moved = 0
        for colour in range(4):  # no two points of a colour share a quad
            for i in range(NU):
                for j in range(NV):
                    if (i % 2) * 2 + (j % 2) != colour:
                        continue
                    u0, v0 = torus.U[i, j], torus.V[i, j]
                    now, worst = torus.around(i, j)
                    best = (now, u0, v0)
                    for step in [spacing / 4, spacing / 8, spacing / 16, spacing / 32]:
                        along_u = step * r / (R + r * math.cos(v0))
                        for du, dv in [(along_u, 0), (-along_u, 0), (0, step), (0, -step)]:
                            torus.P[i, j] = position(u0 + du, v0 + dv)
                            value, low = torus.around(i, j)
                            if (low >= worst or not keep_worst) and value < best[0] - 1e-12:
                                best = (value, u0 + du, v0 + dv)
                        if best[0] < now:
                            break
                    torus.U[i, j], torus.V[i, j] = best[1], best[2]
                    torus.P[i, j] = position(best[1], best[2])
                    moved += best[0] < now
        moved_per_pass.append(moved)
    return moved_per_pass, torus.etas()


def main():
    passes = int(sys.argv[1]) if len(sys.argv) > 1 else 4
    u = 2 * math.pi * np.arange(NV) / NV
    print("rings at v = u - a sin 2u: a, mean eta, worst eta")
    for a in [0.0, 0.1, 0.2, 0.4]:
        mean, worst = Torus(u - a * np.sin(2 * u)).etas()
        print("  %.1f  %.4f  %.4f" % (a, mean, worst))
    for keep_worst in (True, False):
        moved, (mean, worst) = compass_passes(passes, keep_worst)
        print("one-point moves, %s: points moved per pass %s; mean eta %.4f, worst %.4f" % (
            "worst quad around kept" if keep_worst else "no rule", moved, mean, worst))


if __name__ == "__main__":
    main()
