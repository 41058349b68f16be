"""Rotation of a vehicle carrying slosh masses: the coupled equations, solved in closed form.

The vehicle is a rigid body plus S point masses m_j (``engine.dynamics.slosh``). The rigid
body excludes them: its inertia about G0, the CG of the whole vehicle with the masses at rest
(station ``x_cg`` of ``engine.vehicle.mass_properties``, the point the moments are taken
about), is J_0 = I - sum_j m_j [d_Kj x]^T [d_Kj x] with I the full inertia and d_Kj the tank
points. The translational state stays the CG of the whole vehicle (slosh masses included),
whose acceleration the external forces alone set: a_c = F_ext / M (sensed, body axes). It sits
at c = sum_j m_j lambda_j / M from G0.

Newton's law for every mass about G0 (reference 001 §2 and §3 derive the same equations
with Lagrange's; reference 000 §4.1 writes their linear form, ``engine.linearization.plane``):

    J_0 w' + w x J_0 w + sum_j m_j d_j x (w' x d_j + k_j + lambda_j'') + M c x (a_0 - g) = M_0
    t_j . (a_0 - g + w' x d_j + k_j + lambda_j'') = spring_j          (each tank, 2 rows)
    a_0 - g = a_c - c'',   c'' = w' x c + k_c + sum_j mu_j lambda_j''

with d_j = d_Kj + lambda_j, k_j = w x (w x d_j) + 2 w x lambda_j', k_c the same for c,
mu_j = m_j / M and M_0 the external moment about G0. The slosh masses thus react to the tank's
acceleration (the reaction of each is -m_j (a_j - g) at its own position), the free mass no
longer acts as rigid inertia, and the pseudo-gravity moment m_j a lambda_j comes out of the
c x a_c term. The accelerations are linear in (w', lambda''): eliminating
Lambda = sum_j mu_j t_j lambda_j'' (a 3 x 3 solve, I - sum_j mu_j t_j t_j^T) and then w'
(another 3 x 3) gives them without a general solve.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from .slosh import TankState


def skew(v):
    """[v x]: skew(v) @ w = v x w."""
    return ca.vertcat(ca.horzcat(0, -v[2], v[1]), ca.horzcat(v[2], 0, -v[0]),
                      ca.horzcat(-v[1], v[0], 0))


def solve3(a, b):
    """a^-1 b for a 3 x 3 a (adjugate; a is well conditioned here)."""
    c0 = ca.cross(a[1, :].T, a[2, :].T)
    c1 = ca.cross(a[2, :].T, a[0, :].T)
    c2 = ca.cross(a[0, :].T, a[1, :].T)
    det = ca.dot(a[0, :].T, c0)
    return ca.horzcat(c0, c1, c2) @ b / det


@dataclass
class Coupled:
    omega_dot: ca.SX  #: w' (3, rad/s^2)
    lambda_dd: list  #: per tank lambda'' (2, surface axes, m/s^2)
    a0_sensed: ca.SX  #: a_0 - g: sensed acceleration of the body point G0 (3, m/s^2)


def coupled_rates(inertia, omega, moment, a_c, mass, tanks: list[TankState]) -> Coupled:
    """w', lambda_j'' and the sensed acceleration of G0 (module docstring); ``inertia``: the
    full principal inertias (3), ``moment`` every external moment about G0 with the
    inertia-rate and jet-damping terms, ``a_c`` the sensed acceleration of the CG."""
    if not tanks:
        rhs = moment - ca.cross(omega, inertia * omega)
        return Coupled(rhs / inertia, [], a_c)
    mu = [tk.mass / mass for tk in tanks]
    c = sum((m * tk.lam_b for m, tk in zip(mu, tanks, strict=True)), ca.DM.zeros(3))
    c_dot = sum((m * tk.lam_dot_b for m, tk in zip(mu, tanks, strict=True)), ca.DM.zeros(3))
    k_c = ca.cross(omega, ca.cross(omega, c)) + 2 * ca.cross(omega, c_dot)
    j0 = ca.diag(inertia)
    d, k, e = [], [], []
    for tk in tanks:
        j0 = j0 + tk.mass * skew(tk.d_k) @ skew(tk.d_k)  # - m [d x]^T [d x] = + m [d x]^2
        dj = tk.d_k + tk.lam_b
        kj = ca.cross(omega, ca.cross(omega, dj)) + 2 * ca.cross(omega, tk.lam_dot_b)
        d.append(dj)
        k.append(kj)
        e.append(tk.spring - tk.basis.T @ (a_c - k_c + kj))
    # lambda_j'' = t_j^T (Lambda - [(c - d_j) x] w') + e_j;  (I - Q) Lambda = G w' + h
    q = ca.DM.eye(3)
    g = ca.DM.zeros(3, 3)
    h = ca.DM.zeros(3)
    for m, tk, dj, ej in zip(mu, tanks, d, e, strict=True):
        proj = tk.basis @ tk.basis.T
        q = q - m * proj
        g = g - m * proj @ skew(c - dj)
        h = h + m * tk.basis @ ej
    rg = solve3(q, ca.horzcat(g, h))
    r_mat, r_vec = rg[:, 0:3], rg[:, 3]
    lin = [(tk.basis.T @ (r_mat - skew(c - dj)), tk.basis.T @ r_vec + ej)
           for tk, dj, ej in zip(tanks, d, e, strict=True)]
    # rotation: A w' = b
    a_mat = j0 + mass * skew(c) @ skew(c) - mass * skew(c) @ r_mat
    b_vec = (moment - ca.cross(omega, j0 @ omega)
             - mass * ca.cross(c, a_c - k_c - r_vec))
    for tk, dj, kj, (lm, lv) in zip(tanks, d, k, lin, strict=True):
        sd = skew(dj)
        a_mat = a_mat - tk.mass * sd @ sd + tk.mass * sd @ tk.basis @ lm
        b_vec = b_vec - tk.mass * ca.cross(dj, kj + tk.basis @ lv)
    omega_dot = solve3(a_mat, b_vec)
    lam_dd = [lm @ omega_dot + lv for lm, lv in lin]
    big_lambda = r_mat @ omega_dot + r_vec
    a0 = a_c - (ca.cross(omega_dot, c) + k_c + big_lambda)
    return Coupled(omega_dot, lam_dd, a0)
