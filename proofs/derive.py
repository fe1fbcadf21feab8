#!/usr/bin/env python3
"""Symbolic derivations behind deburr's model, and reference values for its tests.

Derives, with SymPy and independently of the Rust code:
  1. M(q) and the Christoffel C(q, q̇) of the two-link SCARA from its Lagrangian (a list of
     rigid bodies), and checks them against the closed form with p1, p2, p3 (proofs/lagrangian.md);
  2. the thesis' ellipse mapping L_ct of (2.36)-(2.41) and its Jacobian, checked against the
     printed J_ct of (2.42) (proofs/ellipse_mapping.md);
  3. the project's normal-distance/arc-length coordinates on the ellipse (proofs/task_coordinates.md);
  4. the linearisation (2.19)-(2.21) of the grinding force (2.17) (proofs/grinding_linearisation.md);
  5. chapter III's closed loops (3.1)-(3.21), each from its predecessors (proofs/chapter3_audit.md);
  6. the removal rate of a round wheel on a general edge (proofs/force_law_on_a_rough_edge.md);
and writes their values at fixed sample points into reference-data/*.json. Run from anywhere:
    python proofs/derive.py
The output is deterministic for the pinned versions in proofs/requirements.txt.
"""
import json
import os
import sys

import mpmath
import sympy as sp

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "reference-data")
DPS = 40
mpmath.mp.dps = DPS


def num(e):
    """A SymPy expression as a float, evaluated with 40 digits."""
    return float(sp.N(e, DPS))


def mat(m):
    return [[num(m[i, j]) for j in range(m.shape[1])] for i in range(m.shape[0])]


def vec(v):
    return [num(x) for x in v]


def write(name, data):
    path = os.path.join(OUT, name)
    with open(path, "w", encoding="utf-8") as f:
        json.dump(data, f, indent=1, sort_keys=True)
        f.write("\n")
    print("wrote", os.path.relpath(path, ROOT))


def read_scara_params():
    """The parameter file, read with a minimal TOML reader (numbers only)."""
    vals = {}
    with open(os.path.join(OUT, "berkeley_scara.toml"), encoding="utf-8") as f:
        for line in f:
            line = line.split("#", 1)[0].strip()
            if "=" in line and not line.startswith("["):
                k, v = (s.strip() for s in line.split("=", 1))
                if not v.startswith('"'):
                    vals[k] = sp.Rational(v)
    return vals


# ---------------------------------------------------------------------------------------------
# 1. The SCARA's dynamics from its Lagrangian
# ---------------------------------------------------------------------------------------------
def scara():
    P = read_scara_params()
    t = sp.symbols("t")
    q1f, q2f = sp.Function("q1")(t), sp.Function("q2")(t)
    l1, l2, l1c, l2c = P["l1"], P["l2"], P["l1c"], P["l2c"]

    # Rigid bodies: (mass, inertia about own centre, centre position, absolute angle).
    # Motor 1 rotor (I1) turns with q1 at the base; link 1 (m2, I2) has its centre at l1c;
    # motor 2 (stator m3, I3c) sits at the elbow and turns with link 1, its rotor (I3) turns with
    # the absolute angle of link 2; link 2 (m4, I4) has its centre at l2c from the elbow; the
    # payload (mp, Ip) sits at the tool. Motor 1's mass m1 is at the base and never moves.
    e1 = sp.Matrix([sp.cos(q1f), sp.sin(q1f)])
    e12 = sp.Matrix([sp.cos(q1f + q2f), sp.sin(q1f + q2f)])
    bodies = [
        (P["m1"], P["i1"], sp.zeros(2, 1), q1f),
        (P["m2"], P["i2"], l1c * e1, q1f),
        (P["m3"], P["i3c"], l1 * e1, q1f),
        (0, P["i3"], l1 * e1, q1f + q2f),
        (P["m4"], P["i4"], l1 * e1 + l2c * e12, q1f + q2f),
        (P["mp"], P["ip"], l1 * e1 + l2 * e12, q1f + q2f),
    ]
    T = 0
    for m, inertia, r, ang in bodies:
        v = r.diff(t)
        T += sp.Rational(1, 2) * m * (v.T * v)[0, 0] + sp.Rational(1, 2) * inertia * ang.diff(t) ** 2
    q1, q2, qd1, qd2 = sp.symbols("q1 q2 qd1 qd2")
    subs = {q1f.diff(t): qd1, q2f.diff(t): qd2}
    T = sp.expand(T.subs(subs).subs({q1f: q1, q2f: q2}))
    q = [q1, q2]
    qd = [qd1, qd2]
    M = sp.Matrix(2, 2, lambda i, j: sp.diff(T, qd[i], qd[j]))
    M = M.applyfunc(sp.simplify)

    # Christoffel form C_kj = sum_i 1/2 (dM_kj/dq_i + dM_ki/dq_j - dM_ij/dq_k) qd_i
    C = sp.zeros(2, 2)
    for k in range(2):
        for j in range(2):
            C[k, j] = sp.simplify(
                sum(
                    sp.Rational(1, 2)
                    * (sp.diff(M[k, j], q[i]) + sp.diff(M[k, i], q[j]) - sp.diff(M[i, j], q[k]))
                    * qd[i]
                    for i in range(2)
                )
            )
    Mdot = sp.Matrix(2, 2, lambda i, j: sum(sp.diff(M[i, j], q[k]) * qd[k] for k in range(2)))
    N = (Mdot - 2 * C).applyfunc(sp.simplify)
    assert sp.simplify(N + N.T) == sp.zeros(2, 2), "Mdot - 2C must be skew-symmetric"

    # The closed form of chapter II with the corrected p2.
    p3 = P["i3"] + P["i4"] + P["ip"] + l2c**2 * P["m4"] + l2**2 * P["mp"]
    p1 = P["i1"] + P["i2"] + P["i3c"] + l1c**2 * P["m2"] + l1**2 * (P["m3"] + P["m4"] + P["mp"]) + p3
    p2 = l1 * l2c * P["m4"] + l1 * l2 * P["mp"]
    p2_printed = l1 * l2c * P["m1"] + l1 * l2 * P["mp"]
    Mp = sp.Matrix([[p1 + 2 * p2 * sp.cos(q2), p3 + p2 * sp.cos(q2)], [p3 + p2 * sp.cos(q2), p3]])
    assert (M - Mp).applyfunc(sp.simplify) == sp.zeros(2, 2), "Lagrangian M must equal the p-form"

    # Kinematics.
    Y = sp.Matrix([l1 * sp.cos(q1) + l2 * sp.cos(q1 + q2), l1 * sp.sin(q1) + l2 * sp.sin(q1 + q2)])
    J = Y.jacobian(q)
    Jdot_qd = sp.Matrix([sum(sp.diff(J[i, j], q[k]) * qd[k] * qd[j] for j in range(2) for k in range(2)) for i in range(2)])

    samples = []
    points = [
        (0.708, 1.6704, -0.3, 1.2),
        (0.0, 0.5, 0.0, 0.0),
        (-1.2, 2.4, 2.0, -1.5),
        (2.5, 0.3, -0.7, -0.2),
        (0.1, 3.0, 1.1, 0.9),
        (-2.9, 1.1, -1.9, 1.7),
    ]
    for a, b, c, d in points:
        s = {q1: sp.Float(a, DPS), q2: sp.Float(b, DPS), qd1: sp.Float(c, DPS), qd2: sp.Float(d, DPS)}
        Cs = C.subs(s)
        samples.append(
            {
                "q": [a, b],
                "qd": [c, d],
                "position": vec(Y.subs(s)),
                "jacobian": mat(J.subs(s)),
                "jdot_qd": vec(Jdot_qd.subs(s)),
                "mass_matrix": mat(M.subs(s)),
                "coriolis": mat(Cs),
                "coriolis_qd": vec(Cs * sp.Matrix([s[qd1], s[qd2]])),
            }
        )
    write(
        "scara_dynamics.json",
        {
            "derivation": "proofs/derive.py section 1; proofs/lagrangian.md",
            "p1": num(p1),
            "p2": num(p2),
            "p3": num(p3),
            "p2_printed": num(p2_printed),
            "samples": samples,
        },
    )


# ---------------------------------------------------------------------------------------------
# 2. The thesis' ellipse mapping (2.36)-(2.42)
# ---------------------------------------------------------------------------------------------
ELLIPSE = {"a": sp.Rational(2, 5), "b": sp.Rational(1, 5), "g": 0, "h": sp.Rational(1, 4)}


def ellipse_thesis():
    a, b, g, h = ELLIPSE["a"], ELLIPSE["b"], ELLIPSE["g"], ELLIPSE["h"]
    x, y, xd, yd = sp.symbols("x y xd yd", real=True)
    xi, eta = sp.symbols("xi eta", positive=True)
    r = a**2 / b**2
    # (2.39)-(2.41) in centred coordinates.
    Delta = sp.sqrt(1 + a**4 * eta**2 / (b**4 * xi**2))
    n0 = sp.Matrix([1, a**2 * eta / (b**2 * xi)]) / Delta
    t0 = sp.Matrix([-a**2 * eta / (b**2 * xi), 1]) / Delta
    Yc = sp.Matrix([xi, eta])
    L = sp.Matrix([n0.dot(Yc), t0.dot(Yc)])
    # The printed closed form after (2.41).
    L_printed = sp.Matrix([xi + a**2 * eta**2 / (b**2 * xi), (1 - a**2 / b**2) * eta]) / Delta
    assert (L - L_printed).applyfunc(sp.simplify) == sp.zeros(2, 1), "printed L_ct = (2.36) centred"
    J = L.jacobian([xi, eta])
    k = eta / xi
    D3 = Delta**3
    J_printed = sp.Matrix(
        [
            [(1 + r * (2 * r - 1) * k**2) / D3, (r * (2 - r) * k + r**3 * k**3) / D3],
            [(1 - r) * r**2 * k**3 / D3, (1 - r) / D3],
        ]
    )
    assert (J - J_printed).applyfunc(sp.simplify) == sp.zeros(2, 2), "printed J_ct = dL_ct/dY"
    # J̇_ct along (xd, yd).
    Jdot = sp.Matrix(2, 2, lambda i, j: sp.diff(J[i, j], xi) * xd + sp.diff(J[i, j], eta) * yd)
    # (2.36) read literally with Y from the origin.
    Yraw = sp.Matrix([xi + g, eta + h])
    L_literal = sp.Matrix([n0.dot(Yraw), t0.dot(Yraw)])

    samples = []
    for px, py, vx, vy in [
        (0.1, 0.4436491673103709, 0.01, -0.0013),
        (0.15, 0.43541, 0.01, -0.002),
        (0.2, 0.42, 0.012, 0.003),
        (0.12, 0.445, -0.004, 0.02),
        (0.18, 0.43, 0.0, 0.0),
    ]:
        s = {xi: sp.Float(px, DPS) - g, eta: sp.Float(py, DPS) - h, xd: sp.Float(vx, DPS), yd: sp.Float(vy, DPS)}
        samples.append(
            {
                "y": [px, py],
                "yd": [vx, vy],
                "l_ct": vec(L.subs(s)),
                "l_ct_literal": vec(L_literal.subs(s)),
                "j_ct": mat(J.subs(s)),
                "jdot_ct": mat(Jdot.subs(s)),
                "n0": vec(n0.subs(s)),
                "t0": vec(t0.subs(s)),
            }
        )
    write(
        "ellipse_thesis_map.json",
        {
            "derivation": "proofs/derive.py section 2; proofs/ellipse_mapping.md",
            "ellipse": {k_: num(v) for k_, v in ELLIPSE.items()},
            "samples": samples,
        },
    )


# ---------------------------------------------------------------------------------------------
# 3. Normal-distance / arc-length coordinates on the ellipse
# ---------------------------------------------------------------------------------------------
def ellipse_normal():
    a, b, g, h = (mpmath.mpf(ELLIPSE[k]) for k in "abgh")
    x_start = mpmath.mpf("0.1")
    th_s = mpmath.acos((x_start - g) / a)
    sigma = lambda th: mpmath.sqrt(a**2 * mpmath.sin(th) ** 2 + b**2 * mpmath.cos(th) ** 2)

    def coords(px, py):
        gfun = lambda th: (px - g - a * mpmath.cos(th)) * (-a * mpmath.sin(th)) + (py - h - b * mpmath.sin(th)) * (b * mpmath.cos(th))
        th = mpmath.findroot(gfun, mpmath.atan2((py - h) / b, (px - g) / a))
        nx, ny = b * mpmath.cos(th) / sigma(th), a * mpmath.sin(th) / sigma(th)
        n = (px - g - a * mpmath.cos(th)) * nx + (py - h - b * mpmath.sin(th)) * ny
        t = mpmath.quad(sigma, [th, th_s])
        return th, n, t

    samples = []
    for px, py in [(0.1, 0.4436491673103709), (0.15, 0.4365), (0.2, 0.424), (0.13, 0.4425), (0.17, 0.4275)]:
        px_, py_ = mpmath.mpf(px), mpmath.mpf(py)
        th, n, t = coords(px_, py_)
        hstep = mpmath.mpf("1e-12")
        jac = []
        for comp in (1, 2):
            row = []
            for dx, dy in ((hstep, 0), (0, hstep)):
                # Central difference at 40 digits: truncation O(h²) = 1e-24, far below f64.
                plus = coords(px_ + dx, py_ + dy)[comp]
                minus = coords(px_ - dx, py_ - dy)[comp]
                row.append(float((plus - minus) / (2 * hstep)))
            jac.append(row)
        samples.append({"y": [px, py], "theta": float(th), "n": float(n), "t": float(t), "j_ct": jac})
    write(
        "ellipse_normal_coords.json",
        {
            "derivation": "proofs/derive.py section 3; proofs/task_coordinates.md",
            "ellipse": {k_: num(v) for k_, v in ELLIPSE.items()},
            "x_start": 0.1,
            "samples": samples,
        },
    )


# ---------------------------------------------------------------------------------------------
# 4. Linearisation of the grinding force (2.19)-(2.21)
# ---------------------------------------------------------------------------------------------
def grinding():
    kgf = sp.Rational("9.80665")
    bw, D, mu, lam = sp.Rational(1, 100), sp.Rational("0.0508"), sp.Rational(7, 10), sp.Rational(1, 10**8) / kgf
    d, vn, vt = sp.symbols("d v_n v_t", positive=True)
    sigma_t = bw / lam
    sigma_n = (sp.Rational("0.285") * D / d + 1) * bw / lam
    Fn = (sigma_t * vt + sigma_n * vn) * d  # plunging branch of (2.17)
    samples = []
    for v_t0, v_n0, d0 in [
        (0.01, 0.0, 0.55e-3),
        (0.01, 0.0, 1.55e-3),
        (0.015, 0.0, 0.5e-3),
        (0.01, 0.001, 0.55e-3),
        (0.02, 0.0005, 0.3e-3),
    ]:
        s = {vt: sp.Float(v_t0, DPS), vn: sp.Float(v_n0, DPS), d: sp.Float(d0, DPS)}
        f0 = num(Fn.subs(s))
        kd = num(sp.diff(Fn, d).subs(s))
        kvn = num(sp.diff(Fn, vn).subs(s))
        kvt = num(sp.diff(Fn, vt).subs(s))
        kd_thesis = num((sigma_t * vt + sigma_n * vn).subs(s))
        m = float(mu)
        samples.append(
            {
                "nominal": {"v_t": v_t0, "v_n": v_n0, "d0": d0},
                "f0": [f0, m * f0],
                "k_e": [[kd, 0.0], [m * kd, 0.0]],
                "b_e": [[kvn, kvt], [m * kvn, m * kvt]],
                "k_e_thesis": [[kd_thesis, 0.0], [m * kd_thesis, 0.0]],
                "f_n0_kgf": num(Fn.subs(s) / kgf),
            }
        )
    write(
        "grinding_linearisation.json",
        {
            "derivation": "proofs/derive.py section 4; proofs/grinding_linearisation.md",
            "params": {"width": float(bw), "wheel_diameter": float(D), "mu": float(mu), "removal_parameter": float(lam)},
            "samples": samples,
        },
    )


# ---------------------------------------------------------------------------------------------
# 5. Chapter III: each closed loop (3.1)-(3.21) from its predecessors (proofs/chapter3_audit.md)
# ---------------------------------------------------------------------------------------------
def chapter3():
    """Asserts, for general 2x2 matrices and vectors, which printed equations of chapter III
    follow from the ones before them; no reference data (the Rust tests hold the code's loops to
    the derived forms, tests/chapter3.rs)."""
    def m2(name, sym=False):
        a, b, c, d = sp.symbols(f"{name}11 {name}12 {name}21 {name}22")
        return sp.Matrix([[a, b], [b if sym else c, d]])

    def v2(name):
        return sp.Matrix(sp.symbols(f"{name}1 {name}2"))

    def zero(e):
        return sp.simplify(sp.expand(e)) == sp.zeros(*e.shape)

    M, C, J, Jd = m2("M", sym=True), m2("C"), m2("J"), m2("Jd")
    qd, Fs, G, F, tau, v = v2("qd"), v2("Fs"), v2("G"), v2("F"), v2("tau"), v2("v")
    X, Xd, Xdd, Xdes, Xddes, Xdddes = v2("X"), v2("Xd"), v2("Xdd"), v2("Xr"), v2("Xrd"), v2("Xrdd")
    Fd = v2("Fdes")
    Ji = J.inv()
    # (3.1) from (2.30): M q̈ + C q̇ + F_s + G = τ − Jᵀ F with q̈ = J⁻¹(Ẍ − J̇ q̇).
    qdd = Ji * (Xdd - Jd * qd)
    assert zero(J * qdd + Jd * qd - Xdd), "(2.26)-(2.27)"
    eq31 = M * qdd + C * qd + Fs + G - (tau - J.T * F)
    # (3.4) in (3.1) gives Ẍ = v (3.5): the residual of (3.1) with τ of (3.4) is M J⁻¹ (Ẍ − v).
    tau34 = M * Ji * v - M * Ji * Jd * qd + C * qd + Fs + G + J.T * F
    assert zero(eq31.subs(dict(zip(tau, tau34))) - M * Ji * (Xdd - v)), "(3.5)"
    # (3.9): (3.1) premultiplied by J⁻ᵀ, with M_t = J⁻ᵀ M J⁻¹, C_t Ẋ = J⁻ᵀ(C − M J⁻¹ J̇) q̇,
    # F_st = J⁻ᵀ F_s, G_t = J⁻ᵀ G, F_act = J⁻ᵀ τ.
    Mt = Ji.T * M * Ji
    Nt = Ji.T * (C * qd - M * Ji * Jd * qd + Fs + G)  # C_t Ẋ + F_st + G_t = N_1
    assert zero(Ji.T * eq31 - (Mt * Xdd + Nt - (Ji.T * tau - F))), "(3.9)"
    # (3.8) from (3.7), and (3.10): F_act of (3.9) with Ẍ of (3.8).
    Md, B, K = sp.diag(*sp.symbols("md1 md2", positive=True)), m2("B"), m2("K")
    Xdd38 = -Md.inv() * (F + B * (Xd - Xddes) + K * (X - Xdes))
    assert zero(Md * Xdd38 + B * (Xd - Xddes) + K * (X - Xdes) + F), "(3.8)"
    dX, dXd = Xdes - X, Xddes - Xd
    G1, G2, G3 = sp.eye(2) - Mt * Md.inv(), Mt * Md.inv() * B, Mt * Md.inv() * K
    Fact = Mt * Xdd38 + Nt + F
    assert zero(Fact - (G1 * F + G2 * dXd + G3 * dX + Nt)), "(3.10)"
    # (3.11)-(3.12): with F = K_e (X − X_d) = −K_e ΔX the law is (G3 − G1 K_e) ΔX + G2 ΔẊ + N1;
    # the printed (G1 K_e + G3) differs by 2 G1 K_e ΔX (erratum E22).
    Ke = m2("Ke")
    F311 = Ke * (X - Xdes)
    Fact312 = Fact.subs(dict(zip(F, F311)))
    assert zero(Fact312 - ((G3 - G1 * Ke) * dX + G2 * dXd + Nt)), "(3.12) derived"
    printed312 = (G1 * Ke + G3) * dX + G2 * dXd + Nt
    assert zero(printed312 - Fact312 - 2 * G1 * Ke * dX), "(3.12) printed"
    # (3.13): the derived (3.12) in (3.9) closes the loop M_d Ẍ + B(Ẋ − Ẋ_d) + (K + K_e)(X − X_d)
    # = 0; the printed one does not (unless G1 K_e = 0, M_t = M_d).
    closed = lambda fact: Mt.inv() * (fact - Nt - F311)
    target = -Md.inv() * (B * (Xd - Xddes) + (K + Ke) * (X - Xdes))
    assert zero(closed(Fact312) - target), "(3.13)"
    assert not zero(closed(printed312) - target), "(3.13) from the printed (3.12)"
    # (3.17) with S = diag(0, 1), S' = I − S is (3.16) row by row, and (3.18)/(3.19) solve it.
    Bd, Kd = sp.diag(*sp.symbols("bd1 bd2")), sp.diag(*sp.symbols("kd1 kd2"))
    S = sp.diag(0, 1)
    Sp = sp.eye(2) - S
    e317 = Md * (Xdd - S * Xdddes) + Bd * (Xd - S * Xddes) + Kd * S * (X - Xdes) + (F - Sp * Fd)
    n, t = 0, 1
    e316n = Md[n, n] * Xdd[n] + Bd[n, n] * Xd[n] + (F[n] - Fd[n])
    e316t = Md[t, t] * (Xdd[t] - Xdddes[t]) + Bd[t, t] * (Xd[t] - Xddes[t]) + Kd[t, t] * (X[t] - Xdes[t]) + F[t]
    assert sp.expand(e317[n] - e316n) == 0 and sp.expand(e317[t] - e316t) == 0, "(3.16)"
    v319 = S * Xdddes - Md.inv() * (Bd * (Xd - S * Xddes) + Kd * S * (X - Xdes) + (F - Sp * Fd))
    assert zero(e317.subs(dict(zip(Xdd, v319)))), "(3.18)/(3.19)"
    # (3.21) with (3.5), no integrators: ë_p + k_d ė_p + k_p e_p = −k_f e_f per direction.
    kp, kd, kf = sp.symbols("kp kd kf")
    e, ed, ef, ndd_d = sp.symbols("e ed ef nddd")
    v321 = ndd_d + kp * e + kd * ed + kf * ef
    edd = ndd_d - v321  # ë_p = n̈_d − n̈, n̈ = v
    assert sp.expand(edd + kd * ed + kp * e + kf * ef) == 0, "(3.21)"
    print("chapter III: (3.1), (3.5), (3.8)-(3.10), (3.13), (3.16)-(3.21) follow; (3.12) as printed does not (E22)")


# ---------------------------------------------------------------------------------------------
# 6. The removal rate of a round wheel on a general edge (proofs/force_law_on_a_rough_edge.md)
# ---------------------------------------------------------------------------------------------
def rough_edge():
    """Asserts the removal-rate identities of proofs/force_law_on_a_rough_edge.md for a wheel of
    radius R: (a) traversing at v_t, the material newly inside the wheel per unit advance is the
    stock's depth at the leading intersection, d_f = R - sqrt(R^2 - L^2) (L its distance ahead of
    the tip), the flat edge's d when the stock is flat; (b) plunging at v_n over a flat stock of
    depth d, the rate is v_n times the chord 2 R sin(theta), theta = arccos(1 - d/R) of (2.10),
    half of it on the leading side; (c) that half, R sin(theta), and the exact arc R theta both
    tend to sqrt(2 R d) = sqrt(D d) as d -> 0, while (2.11)'s arc tends to R (pi/2 - 1) (E9)."""
    R, L, delta, d, phi = sp.symbols("R L delta d phi", positive=True)
    sp_ = sp.symbols("sp", real=True)
    wheel = lambda x, shift: sp.sqrt(R**2 - (x - shift) ** 2)  # height of the boundary above its lowest
    # (a) the crescent between the wheel at 0 and at delta, over [0, L], per unit delta at delta -> 0
    # (differentiated under the integral: the crescent's thickness per unit delta, then integrated)
    rate = sp.integrate(sp.diff(wheel(sp_, delta), delta).subs(delta, 0), (sp_, 0, L))
    assert sp.simplify(rate - (R - sp.sqrt(R**2 - L**2))) == 0, "(a) crescent"
    # with the flat stock at depth d the intersection is at L = sqrt(2 R d - d^2): d_f = d
    e = sp.symbols("e", positive=True)  # R = d + e: the depth is less than the radius
    flat = (R - sp.sqrt(R**2 - L**2)).subs(L, sp.sqrt(2 * R * d - d**2)).subs(R, d + e)
    assert sp.simplify(flat - d) == 0, "(a) flat"
    # (b) the plunge: the wheel's boundary inside a flat stock, outward normal (sin phi, cos phi),
    # velocity (0, v_n): rate per v_n = integral of cos(phi) R dphi over |phi| <= theta
    theta = sp.acos(1 - d / R)
    chord = sp.integrate(sp.cos(phi) * R, (phi, -theta, theta))
    assert sp.simplify(chord - 2 * sp.sqrt(2 * R * d - d**2)) == 0, "(b) chord"
    # the leading half, R sin(theta), against the exact arc R theta of (2.10) and (2.11)'s
    lead, arc, printed = R * sp.sin(theta), R * theta, R * (sp.pi / 2 - 1) + d
    assert sp.limit(lead / sp.sqrt(2 * R * d), d, 0) == 1 and sp.limit(arc / sp.sqrt(2 * R * d), d, 0) == 1
    assert sp.simplify(sp.limit(printed, d, 0) - R * (sp.pi / 2 - 1)) == 0, "(c) E9: the printed arc does not vanish"
    print("rough edge: crescent rate = leading depth; plunge = chord; R sin(theta) ~ R theta ~ sqrt(D d)")


if __name__ == "__main__":
    scara()
    ellipse_thesis()
    ellipse_normal()
    grinding()
    chapter3()
    rough_edge()
    sys.exit(0)
