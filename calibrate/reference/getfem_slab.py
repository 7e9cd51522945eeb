#!/usr/bin/python3
"""An independent check of the phantom's shell FEM (calibrate/shell_fem.cpp) with GetFEM.

The flap as a 3D solid: quadratic (27-node, isoparametric) hexahedra over the cast-in-place
mid-surface of the phantom (CastHeight in calibrate/phantom.cpp), extruded half a thickness
along the normal on each side; the 3D compressible Neo-Hookean law whose plane-stress limit the
shell's membrane uses, W = mu/2 (I1 - 3 - 2 ln J) + lambda/2 (ln J)^2, with the shell's E, nu,
density and thickness; gravity; frictionless penalty contact of the bottom face against the
kidney ellipsoid and the tumour sphere (the shell's pressure per metre of penetration and its
distance estimate); the mid-surface line at x_min pinned (the shell's hinge) or the whole end
face clamped. GetFEM assembles the energy, its gradient and its Hessian from the weak-form
language (automatic differentiation); a Newton loop with an energy line search here eliminates
the pinned and grasped DOFs. The protocol (grasp points, displacements, marker layout) is read
from a phantom measurements file, and the markers are written in the same format, so they can
be compared with (or fitted like) the shell's. Usage: see calibrate/reference/README.md.
"""
import argparse
import csv
import math
import sys
import time

try:
    import numpy as np
    import scipy.sparse as sp
    import scipy.sparse.linalg as spla
    import yaml

    import getfem as gf
except ImportError as missing:  # python3-getfem is not in ci/install-deps.sh: CTest skips on 77
    print(f"getfem_slab.py: {missing} (apt-get install --no-install-recommends python3-getfem python3-yaml)")
    sys.exit(77)

BOTTOM = 1  # mesh region: the faces on the kidney side


def read_scene(path):
    with open(path) as f:
        s = yaml.safe_load(f)
    mm = 1e-3
    return {
        "name": s["name"],
        "kidney_c": np.array(s["kidney"]["centre_mm"], float) * mm,
        "kidney_a": np.array(s["kidney"]["semi_axes_mm"], float) * mm,
        "tumour_c": np.array(s["tumour"]["centre_mm"], float) * mm,
        "tumour_r": s["tumour"]["radius_mm"] * mm,
        "x": np.array(s["fat"]["x_range_mm"], float) * mm,
        "y": np.array(s["fat"]["y_range_mm"], float) * mm,
        "t": s["fat"]["thickness_mm"] * mm,
        "rho": float(s["fat"]["density_kg_m3"]),
        "capture": s["task"]["capture_radius_mm"] * mm,
    }


def cast_height(sc, x, y):
    """The shell's stress-free mid-surface height (phantom.cpp, CastHeight), vectorised."""
    clear = 0.5 * sc["t"]
    c, r = sc["kidney_c"], sc["kidney_a"] + clear
    u, v = (x - c[0]) / r[0], (y - c[1]) / r[1]
    rho = np.hypot(u, v)
    z = np.where(rho < 1, c[2] + r[2] * np.sqrt(np.clip(1 - rho * rho, 0, None)),
                 c[2] - 1.5 * (rho - 1) * min(r[0], r[1]))
    tc, rt = sc["tumour_c"], sc["tumour_r"] + clear
    d2 = (x - tc[0]) ** 2 + (y - tc[1]) ** 2
    cap = tc[2] + np.sqrt(np.clip(rt * rt - d2, 0, None))
    return np.where(d2 < rt * rt, np.maximum(z, cap), z)


def read_protocol(path):
    """Grasp points, displacements and marker layout (m) of a phantom measurements file."""
    layout, grasps = {}, {}
    with open(path) as f:
        rows = [line for line in f if not line.startswith("#")]
    for r in csv.DictReader(rows):
        layout[int(r["marker"])] = (float(r["marker_x_mm"]) * 1e-3, float(r["marker_y_mm"]) * 1e-3)
        if r["grasp"] == "rest":
            continue
        g = grasps.setdefault(int(r["grasp"]), {"point": (float(r["grasp_x_mm"]) * 1e-3,
                                                          float(r["grasp_y_mm"]) * 1e-3), "disp": {}})
        g["disp"][int(r["step"])] = np.array([float(r[k]) for k in ("disp_x_mm", "disp_y_mm", "disp_z_mm")]) * 1e-3
    markers = np.array([layout[i] for i in sorted(layout)])
    trials = [(grasps[k]["point"], [grasps[k]["disp"][s] for s in sorted(grasps[k]["disp"])]) for k in sorted(grasps)]
    return markers, trials


def read_markers(path):
    """{(grasp, step): (n, 3) marker positions, m}; rest is ('rest', -1)."""
    out = {}
    with open(path) as f:
        rows = [line for line in f if not line.startswith("#")]
    for r in csv.DictReader(rows):
        key = ("rest", -1) if r["grasp"] == "rest" else (int(r["grasp"]), int(r["step"]))
        out.setdefault(key, {})[int(r["marker"])] = [float(r[k]) * 1e-3 for k in ("x_mm", "y_mm", "z_mm")]
    return {k: np.array([v[i] for i in sorted(v)]) for k, v in out.items()}


class Slab:
    """A hyperelastic solid sheet over a mid-surface z = height(x, y), on a structured Q2 mesh."""

    def __init__(self, x_range, y_range, t, height, n_xy, layers, mu, lam, rho_g, obstacles,
                 contact_k, normal_step, quad_order):
        nx, ny = n_xy
        gf.util_trace_level(0)
        gf.util_warning_level(0)
        # The mesh in parameter coordinates (u, v, s): s across the thickness.
        u = np.linspace(x_range[0], x_range[1], 2 * nx + 1)
        v = np.linspace(y_range[0], y_range[1], 2 * ny + 1)
        s = np.linspace(-t / 2, t / 2, 2 * layers + 1)
        gt = gf.GeoTrans("GT_QK(3,2)")
        ref = gt.pts()  # 3 x 27, in {0, .5, 1}: x fastest, then y, then z
        self.m = gf.Mesh("empty", 3)
        offs = (2 * ref).astype(int)
        for c in range(layers):
            for b in range(ny):
                for a in range(nx):
                    pts = np.vstack([u[2 * a + offs[0]], v[2 * b + offs[1]], s[2 * c + offs[2]]])
                    self.m.add_convex(gt, pts)
        expected = len(u) * len(v) * len(s)
        if self.m.nbpts() != expected:
            raise RuntimeError(f"mesh has {self.m.nbpts()} points, expected {expected}")
        self.m.set_region(BOTTOM, self.m.outer_faces_with_direction([0.0, 0.0, -1.0], 0.01))
        self.mf = gf.MeshFem(self.m, 3)
        self.mf.set_fem(gf.Fem("FEM_QK(3,2)"))
        self.param = self.mf.basic_dof_nodes().T.copy()  # ndof x 3, (u, v, s) of each DOF
        # Map to the cast-in-place solid: X = M(u, v) + s n(u, v), n by central differences.
        p = self.m.pts()
        h = lambda x, y: height(x, y)
        du = (h(p[0] + normal_step, p[1]) - h(p[0] - normal_step, p[1])) / (2 * normal_step)
        dv = (h(p[0], p[1] + normal_step) - h(p[0], p[1] - normal_step)) / (2 * normal_step)
        n = np.vstack([-du, -dv, np.ones_like(du)])
        n /= np.linalg.norm(n, axis=0)
        mid = np.vstack([p[0], p[1], h(p[0], p[1])])
        self.m.set_pts(mid + p[2] * n)
        self.mim = gf.MeshIm(self.m, gf.Integ(f"IM_GAUSS_PARALLELEPIPED(3,{quad_order})"))
        self.X = self.mf.basic_dof_nodes().T.copy()
        vols = self.m.convex_area()
        if not np.all(vols > 0):
            raise RuntimeError("the mapped mesh has degenerate elements; raise --normal-step-mm")
        self.md = gf.Model("real")
        self.md.add_fem_variable("u", self.mf)
        for name, val in (("mu", mu), ("lam", lam), ("rhog", rho_g), ("kc", contact_k)):
            self.md.add_initialized_data(name, [val])
        self.md.add_macro("F", "(Id(3)+Grad_u)")
        self.w_elastic = "mu/2*(Norm_sqr(F)-3-2*log(Det(F)))+lam/2*sqr(log(Det(F)))"
        self.w_gravity = "rhog*u(3)"
        contact = []
        for i, ob in enumerate(obstacles):
            self.md.add_initialized_data(f"C{i}", list(ob["centre"]))
            if ob["kind"] == "ellipsoid":
                self.md.add_initialized_data(f"A{i}", list(ob["axes"]))
                q = f"(X+u-C{i})"
                gap = f"((Norm_sqr({q}./A{i})-1)/Norm(2*{q}./(A{i}.*A{i})))"
            else:
                self.md.add_initialized_data(f"R{i}", [ob["radius"]])
                gap = f"(Norm(X+u-C{i})-R{i})"
            contact.append(f"kc/2*sqr(neg_part({gap}))")
        self.w_contact = "+".join(contact) if contact else "0"
        # The first variation of the elastic and gravity energies, written out (P = mu (F - F^-T) +
        # lambda ln J F^-T): GetFEM then differentiates once for the tangent, 2.5x faster than
        # from the potential (same residual and tangent to round-off). Contact stays a potential.
        self.md.add_nonlinear_term(self.mim, "(mu*(F-Inv(F)')+lam*log(Det(F))*Inv(F)'):Grad_Test_u+rhog*Test_u(3)")
        if contact:
            self.md.add_nonlinear_term(self.mim, self.w_contact, BOTTOM)
        self.U = np.zeros(self.X.shape[0])

    def energy(self, U):
        self.md.set_variable("u", U)
        e = gf.asm("generic", self.mim, 0, self.w_elastic + "+" + self.w_gravity, -1, self.md)
        e += gf.asm("generic", self.mim, 0, self.w_contact, BOTTOM, self.md)
        return e if np.isfinite(e) else math.inf

    def tangent(self, U):
        self.md.set_variable("u", U)
        self.md.assembly("build_all")
        k = self.md.tangent_matrix()
        k.to_csc()
        jc, ir = k.csc_ind()
        n = len(U)
        mat = sp.csc_matrix((k.csc_val(), ir, jc), shape=(n, n))
        return mat, -np.asarray(self.md.rhs())  # gradient = -rhs

    def solve(self, fixed, max_iter=60, force_tol=1e-9, step_tol=1e-10):
        """Static equilibrium from self.U, the DOFs in `fixed` (bool mask) held. Returns iterations."""
        free = ~fixed
        e = self.energy(self.U)
        if not np.isfinite(e):
            raise RuntimeError("start state has inverted elements")
        shift = 0.0
        for it in range(max_iter):
            k, g = self.tangent(self.U)
            gf_ = g[free]
            if np.abs(gf_).max() < force_tol:
                return it
            kff = k[free][:, free].tocsc()
            scale = np.abs(kff.diagonal()).max()
            eye = sp.identity(kff.shape[0], format="csc")
            while True:
                try:
                    d = -spla.splu(kff + shift * scale * eye, permc_spec="MMD_AT_PLUS_A").solve(gf_)
                    if np.all(np.isfinite(d)) and d @ gf_ < 0:
                        break
                except RuntimeError:
                    pass
                shift = max(shift * 10, 1e-10)
                if shift > 1:
                    raise RuntimeError("no descent direction")
            alpha, slope = 1.0, d @ gf_
            while True:
                trial = self.U.copy()
                trial[free] += alpha * d
                e_trial = self.energy(trial)
                if e_trial <= e + 1e-4 * alpha * slope:
                    break
                alpha *= 0.5
                if alpha < 1e-6:
                    break
            if alpha < 1e-6:
                # Round-off: the energy cannot resolve the decrease of a tiny step.
                if np.abs(d).max() < 1e3 * step_tol:
                    return it
                raise RuntimeError(f"line search failed (max force {np.abs(gf_).max():.3e} N)")
            self.U, e = trial, e_trial
            shift = shift * 0.1 if alpha == 1 else max(shift * 10, 1e-10)
            if shift < 1e-12:
                shift = 0.0
            if alpha == 1 and np.abs(d).max() < step_tol:
                return it + 1
        raise RuntimeError(f"no convergence in {max_iter} iterations")

    def move(self, fixed, target, max_halvings=6):
        """Carries the fixed DOFs to target[fixed] with a tangent predictor, halving on failure."""
        start = self.U.copy()
        frac_done, frac = 0.0, 1.0
        iters, halvings = 0, 0
        while frac_done < 1.0 - 1e-12:
            frac = min(frac, 1.0 - frac_done)
            base = self.U.copy()
            goal = start[fixed] + (frac_done + frac) * (target[fixed] - start[fixed])
            k, _ = self.tangent(base)
            free = ~fixed
            dc = goal - base[fixed]
            pred = base.copy()
            pred[fixed] = goal
            try:
                kff = k[free][:, free].tocsc()
                pred[free] += -spla.splu(kff, permc_spec="MMD_AT_PLUS_A").solve(k[free][:, fixed] @ dc)
            except RuntimeError:
                pass
            if not np.isfinite(self.energy(pred)):
                pred[free] = base[free]
                pred[fixed] = goal
            try:
                if not np.isfinite(self.energy(pred)):
                    raise RuntimeError("inverted")
                self.U = pred
                iters += self.solve(fixed)
                frac_done += frac
            except RuntimeError:
                self.U = base
                frac *= 0.5
                halvings += 1
                if halvings > max_halvings:
                    raise
        return iters

    def at(self, dofs):
        """Current positions of the DOF triples `dofs` (n x 3 indices)."""
        return self.X[dofs[:, 0]] + self.U[dofs]


def dof_triples(param, points, tol=1e-9):
    """For each (u, v, s) point, the indices of its x, y, z DOFs."""
    out = []
    for q in points:
        idx = np.flatnonzero(np.all(np.abs(param - q) < tol, axis=1))
        if len(idx) != 3:
            raise RuntimeError(f"no DOF triple at {q} (markers must be nodes of the mesh)")
        out.append(idx)
    return np.array(out)


def shape_from_surface(slab, grid):
    """Displacements that put the mid-surface on `grid` (nv x nu x 3 positions over the flap) and the
    rest of the solid along its normals (Kirchhoff), for restarting from another model's shape."""
    nv, nu = grid.shape[:2]
    gu = np.gradient(grid, axis=1)
    gv = np.gradient(grid, axis=0)
    normal = np.cross(gu, gv)
    normal /= np.linalg.norm(normal, axis=2, keepdims=True)
    p = slab.param
    lo, hi = p.min(axis=0), p.max(axis=0)
    fu = (p[:, 0] - lo[0]) / (hi[0] - lo[0]) * (nu - 1)
    fv = (p[:, 1] - lo[1]) / (hi[1] - lo[1]) * (nv - 1)
    iu = np.minimum(fu.astype(int), nu - 2)
    iv = np.minimum(fv.astype(int), nv - 2)
    a, b = (fu - iu)[:, None], (fv - iv)[:, None]
    def lerp(f):
        return ((1 - a) * (1 - b) * f[iv, iu] + a * (1 - b) * f[iv, iu + 1] + (1 - a) * b * f[iv + 1, iu] +
                a * b * f[iv + 1, iu + 1])
    n = lerp(normal)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    pos = lerp(grid) + p[:, 2:3] * n
    comp = np.arange(len(slab.U)) % 3
    return pos[np.arange(len(comp)), comp] - slab.X[np.arange(len(comp)), comp]


def read_surfaces(path):
    """{(grasp, step): nv x nu x 3} from a surface CSV (grasp,step,iu,iv,x_m,y_m,z_m)."""
    data = {}
    with open(path) as f:
        for r in csv.DictReader(f):
            data.setdefault((int(r["grasp"]), int(r["step"])), []).append(
                (int(r["iu"]), int(r["iv"]), float(r["x_m"]), float(r["y_m"]), float(r["z_m"])))
    out = {}
    for key, rows in data.items():
        nu, nv = max(r[0] for r in rows) + 1, max(r[1] for r in rows) + 1
        g = np.zeros((nv, nu, 3))
        for r in rows:
            g[r[1], r[0]] = r[2:]
        out[key] = g
    return out


def cantilever(args):
    """The shell test's cantilever: 80 x 10 x 3 mm, nu = 0, E = 70 MPa, clamped, gravity."""
    e, rho, t, L, w = 70e6, 1070.0, 3e-3, 80e-3, 10e-3
    n = int(round(L / (args.element_mm * 1e-3)))
    slab = Slab((0, L), (-w / 2, w / 2), t, lambda x, y: 0 * x, (n, max(1, round(n * w / L))),
                args.layers, e / 2, 0.0, rho * 9.81, [], 0.0, 1e-3, args.quad_order)
    fixed = slab.param[:, 0] < 1e-12
    slab.solve(fixed)
    tip = dof_triples(slab.param, [(L, 0, 0)])
    beam = rho * 9.81 * t * w * L ** 4 / (8 * e * w * t ** 3 / 12)
    sag = -slab.U[tip[0][2]]
    print(f"cantilever tip deflection {sag * 1e3:.4f} mm, Euler-Bernoulli {beam * 1e3:.4f} mm")
    # Q2 solids are within 0.1 % of the beam here; 0.5 % leaves room for the shear and 3D terms.
    if abs(sag - beam) > 0.005 * beam:
        sys.exit(f"cantilever: {sag * 1e3:.4f} mm is more than 0.5 % from {beam * 1e3:.4f} mm")


def rms_max(a, b, layout, point, occlusion):
    keep = np.linalg.norm(layout - np.asarray(point), axis=1) > occlusion
    d = np.linalg.norm(a[keep] - b[keep], axis=1)
    return math.sqrt((d ** 2).mean()) * 1e3, d.max() * 1e3, int(np.argmax(d))


def write_markers(path, scene, layout, rest, trials, results, model):
    with open(path, "w", newline="") as f:
        f.write("# retractbench phantom measurements\n# format: retractbench-phantom 1\n")
        f.write(f"# scene: {scene['name']}\n# units: mm\n# frame: scene\n# marker_layout: flat-sheet\n")
        f.write("# noise_sigma_mm: 0\n# generator: " + " ".join(sys.argv) + "\n# seed: 0\n")
        f.write(f"# model: {model}\n")
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["grasp", "grasp_x_mm", "grasp_y_mm", "step", "disp_x_mm", "disp_y_mm", "disp_z_mm",
                    "marker", "marker_x_mm", "marker_y_mm", "x_mm", "y_mm", "z_mm"])
        mm = lambda v: f"{v * 1e3:.4f}"
        for i, (lx, ly) in enumerate(layout):
            w.writerow(["rest", "", "", "", "", "", "", i, mm(lx), mm(ly)] + [mm(c) for c in rest[i]])
        for g, (point, disps) in enumerate(trials):
            for k, d in enumerate(disps):
                if (g, k) not in results:
                    continue
                for i, (lx, ly) in enumerate(layout):
                    w.writerow([g, mm(point[0]), mm(point[1]), k] + [mm(c) for c in d] + [i, mm(lx), mm(ly)] +
                               [mm(c) for c in results[(g, k)][i]])


def compare(args):
    """RMS / max marker differences (visible markers) between two files of the protocol, per step."""
    layout, trials = read_protocol(args.protocol)
    a, b = read_markers(args.compare[0]), read_markers(args.compare[1])
    rows = [["grasp", "grasp_x_mm", "grasp_y_mm", "step", "displacement_mm", "rms_mm", "max_mm", "worst_marker"]]
    for key in [("rest", -1)] + [(g, k) for g in range(len(trials)) for k in range(len(trials[g][1]))]:
        if key not in a or key not in b:
            continue
        if key[0] == "rest":
            r = rms_max(a[key], b[key], layout, (math.inf, math.inf), 0.0)
            rows.append(["rest", "", "", "", "", f"{r[0]:.3f}", f"{r[1]:.3f}", r[2]])
            continue
        point, disps = trials[key[0]]
        r = rms_max(a[key], b[key], layout, point, args.occlusion_mm * 1e-3)
        rows.append([key[0], f"{point[0] * 1e3:g}", f"{point[1] * 1e3:g}", key[1],
                     f"{np.linalg.norm(disps[key[1]]) * 1e3:.1f}", f"{r[0]:.3f}", f"{r[1]:.3f}", r[2]])
    out = open(args.summary_out, "w", newline="") if args.summary_out else sys.stdout
    out.write(f"# {args.compare[0]} - {args.compare[1]}; RMS and max over the markers more than "
              f"{args.occlusion_mm} mm from the grasp point\n")
    csv.writer(out, lineterminator="\n").writerows(rows)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", default="data/scenes/phantom-v1.yaml")
    ap.add_argument("--protocol", default="data/phantom/phantom-v1.csv", help="phantom file: grasps, displacements, markers")
    ap.add_argument("--shell", help="noise-free shell markers (phantom synthesize --noise-mm 0) to compare with")
    ap.add_argument("--youngs-kpa", type=float, default=27.04)
    ap.add_argument("--poisson", type=float, default=0.4287)
    ap.add_argument("--contact-stiffness", type=float, default=1e7, help="Pa/m, as the shell's")
    ap.add_argument("--element-mm", type=float, default=2.5, help="in-plane hex size (Q2: nodes every half)")
    ap.add_argument("--layers", type=int, default=1, help="Q2 elements through the thickness")
    ap.add_argument("--quad-order", type=int, default=5, help="Gauss order per direction")
    ap.add_argument("--normal-step-mm", type=float, default=2.5, help="central-difference step of the normals")
    ap.add_argument("--support", choices=["hinge", "clamp"], default="hinge",
                    help="x_min edge: pin the mid-surface line (the shell's) or the whole end face")
    ap.add_argument("--max-increment-mm", type=float, default=2.5, help="largest tip move per solve, as the shell's")
    ap.add_argument("--grasp", type=int, action="append", help="grasp index (repeatable; default all)")
    ap.add_argument("--occlusion-mm", type=float, default=6.0)
    ap.add_argument("--markers-out", help="write the markers here (phantom CSV format)")
    ap.add_argument("--summary-out", help="write per-step differences to the shell here (CSV)")
    ap.add_argument("--surface-out", help="write the mid-surface on the shell's grid at every step here (CSV, m), "
                    "to restart the shell FEM from")
    ap.add_argument("--restart-from", help="surface CSV of another model (same columns as --surface-out): at each of "
                    "its steps also solve from its shape and report the energies (is the equilibrium unique?)")
    ap.add_argument("--surface-mm", type=float, default=2.5, help="grid spacing of --surface-out")
    ap.add_argument("--cantilever", action="store_true", help="only the cantilever validation")
    ap.add_argument("--compare", nargs=2, metavar=("A.csv", "B.csv"),
                    help="no solve: per-step marker differences between two marker files")
    args = ap.parse_args()
    if args.cantilever:
        return cantilever(args)
    if args.compare:
        return compare(args)

    t0 = time.process_time()
    sc = read_scene(args.scene)
    layout, trials = read_protocol(args.protocol)
    e, nu = args.youngs_kpa * 1e3, args.poisson
    mu, lam = e / (2 * (1 + nu)), e * nu / ((1 + nu) * (1 - 2 * nu))
    h = args.element_mm * 1e-3
    n_xy = (int(round((sc["x"][1] - sc["x"][0]) / h)), int(round((sc["y"][1] - sc["y"][0]) / h)))
    obstacles = [{"kind": "ellipsoid", "centre": sc["kidney_c"], "axes": sc["kidney_a"]},
                 {"kind": "sphere", "centre": sc["tumour_c"], "radius": sc["tumour_r"]}]
    slab = Slab(sc["x"], sc["y"], sc["t"], lambda x, y: cast_height(sc, x, y), n_xy, args.layers, mu, lam,
                sc["rho"] * 9.81, obstacles, args.contact_stiffness, args.normal_step_mm * 1e-3, args.quad_order)
    ndof = slab.X.shape[0]
    edge = np.abs(slab.param[:, 0] - sc["x"][0]) < 1e-9
    pinned = edge & (np.abs(slab.param[:, 2]) < 1e-9) if args.support == "hinge" else edge
    marker_dofs = dof_triples(slab.param, [(x, y, 0.0) for x, y in layout])
    surf_n = [int(round((r[1] - r[0]) / (args.surface_mm * 1e-3))) + 1 for r in (sc["x"], sc["y"])]
    surf_uv = [(sc["x"][0] + i * (sc["x"][1] - sc["x"][0]) / (surf_n[0] - 1),
                sc["y"][0] + j * (sc["y"][1] - sc["y"][0]) / (surf_n[1] - 1)) for j in range(surf_n[1]) for i in range(surf_n[0])]
    surf_dofs = dof_triples(slab.param, [(x, y, 0.0) for x, y in surf_uv], tol=1e-7) if args.surface_out else None
    surface = []
    model = (f"GetFEM {gf.__version__ if hasattr(gf, '__version__') else '5.4'} 3D compressible Neo-Hookean, Q2 hexahedra "
             f"{n_xy[0]} x {n_xy[1]} x {args.layers}, {ndof} DOFs, E = {args.youngs_kpa} kPa, nu = {nu}, "
             f"rho = {sc['rho']} kg/m^3, t = {sc['t'] * 1e3} mm, {args.support} at x_min, penalty contact "
             f"{args.contact_stiffness:g} Pa/m")
    print(model, flush=True)

    it = slab.solve(pinned)
    rest_u = slab.U.copy()
    rest = slab.at(marker_dofs)
    print(f"rest: {it} Newton iterations, {time.process_time() - t0:.0f} s CPU", flush=True)
    shell = read_markers(args.shell) if args.shell else None
    rows = []
    if shell is not None:
        d = np.linalg.norm(rest - shell[("rest", -1)], axis=1)
        rows.append(["rest", "", "", "", "", f"{math.sqrt((d ** 2).mean()) * 1e3:.3f}", f"{d.max() * 1e3:.3f}", int(np.argmax(d))])
        print(f"rest vs shell: RMS {rows[-1][5]} mm, max {rows[-1][6]} mm (marker {rows[-1][7]})", flush=True)
    results = {}
    restart = read_surfaces(args.restart_from) if args.restart_from else None
    for g, (point, disps) in enumerate(trials):
        if args.grasp and g not in args.grasp:
            continue
        slab.U = rest_u.copy()
        grasped_nodes = np.linalg.norm(slab.param[:, :2] - np.asarray(point), axis=1) <= sc["capture"]
        grasped = grasped_nodes & ~pinned
        fixed = pinned | grasped
        comp = np.arange(ndof) % 3
        done = np.zeros(3)
        for k, disp in enumerate(disps):
            n_inc = max(1, math.ceil(np.linalg.norm(disp - done) / (args.max_increment_mm * 1e-3) - 1e-9))
            start = done.copy()
            iters = 0
            for s in range(1, n_inc + 1):
                done = start + (disp - start) * s / n_inc
                target = slab.U.copy()
                target[grasped] = rest_u[grasped] + done[comp[grasped]]
                iters += slab.move(fixed, target)
            results[(g, k)] = slab.at(marker_dofs)
            if restart is not None and (g, k) in restart:
                cont_u, e_cont = slab.U.copy(), slab.energy(slab.U)
                start = shape_from_surface(slab, restart[(g, k)])
                start[fixed] = cont_u[fixed]
                slab.U = start
                e_start = slab.energy(start)
                try:
                    n_it = slab.solve(fixed, max_iter=200)
                    e_re = slab.energy(slab.U)
                    r_re = rms_max(slab.at(marker_dofs), results[(g, k)], layout, point, args.occlusion_mm * 1e-3)
                    print(f"  restart from {args.restart_from}: E continued {e_cont * 1e3:.6f} mJ, E at its shape "
                          f"{e_start * 1e3:.6f} mJ, E restarted {e_re * 1e3:.6f} mJ ({n_it} iterations); restarted vs "
                          f"continued RMS {r_re[0]:.3f} mm, max {r_re[1]:.3f} mm", flush=True)
                    if shell is not None:
                        r_sh = rms_max(slab.at(marker_dofs), shell[(g, k)], layout, point, args.occlusion_mm * 1e-3)
                        print(f"  restarted vs shell RMS {r_sh[0]:.3f} mm, max {r_sh[1]:.3f} mm", flush=True)
                except RuntimeError as err:
                    print(f"  restart failed: {err} (E at its shape {e_start * 1e3:.6f} mJ)", flush=True)
                slab.U = cont_u
            if surf_dofs is not None:
                surface += [[g, k, i % surf_n[0], i // surf_n[0]] + list(p) for i, p in enumerate(slab.at(surf_dofs))]
            line = f"grasp {g} ({point[0] * 1e3:g}, {point[1] * 1e3:g}) step {k}: {iters} Newton iterations"
            if shell is not None:
                r, mx, worst = rms_max(results[(g, k)], shell[(g, k)], layout, point, args.occlusion_mm * 1e-3)
                d_all = np.linalg.norm(results[(g, k)] - shell[(g, k)], axis=1)
                rows.append([g, f"{point[0] * 1e3:g}", f"{point[1] * 1e3:g}", k, f"{np.linalg.norm(disp) * 1e3:.1f}",
                             f"{r:.3f}", f"{mx:.3f}", worst, f"{math.sqrt((d_all ** 2).mean()) * 1e3:.3f}"])
                line += f"; vs shell (visible) RMS {r:.3f} mm, max {mx:.3f} mm (marker {worst})"
            print(line + f"; {time.process_time() - t0:.0f} s CPU", flush=True)
    if args.surface_out:
        with open(args.surface_out, "w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(["grasp", "step", "iu", "iv", "x_m", "y_m", "z_m"])
            w.writerows([r[:4] + [f"{c:.9e}" for c in r[4:]] for r in surface])
    if args.markers_out:
        write_markers(args.markers_out, sc, layout, rest, trials, results, model)
    if args.summary_out and shell is not None:
        with open(args.summary_out, "w", newline="") as f:
            f.write(f"# {model}\n# command: {' '.join(sys.argv)}\n")
            f.write(f"# RMS and max over the markers more than {args.occlusion_mm} mm from the grasp point; "
                    "rms_all_mm over all 25\n")
            w = csv.writer(f, lineterminator="\n")
            w.writerow(["grasp", "grasp_x_mm", "grasp_y_mm", "step", "displacement_mm", "rms_mm", "max_mm",
                        "worst_marker", "rms_all_mm"])
            w.writerows(rows)
    print(f"total {time.process_time() - t0:.0f} s CPU")


if __name__ == "__main__":
    main()
