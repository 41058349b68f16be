"""Anderson acceleration of a batched fixed-point iteration x <- G(x).

Walker and Ni, "Anderson acceleration for fixed-point iterations", SIAM J. Numer. Anal. 49(4),
2011, Algorithm AA (undamped): with residuals f_i = G(x_i) - x_i of the last m + 1 iterates,
gamma minimises |f_k - dF gamma| (dF the differences of successive residuals) and the next
iterate is G(x_k) - dG gamma (dG those of G). Each sample of the batch (leading axis) solves
its own m x m normal equations, so a batched run gives each sample its one-sample result.
"""

from __future__ import annotations

import numpy as np


def anderson_step(xs: list[np.ndarray], gs: list[np.ndarray], depth: int) -> np.ndarray:
    """Next iterate (N, d) from the iterates xs and their images gs (lists of (N, d), oldest
    first); uses the last depth + 1 of them, plain G(x) when there is only one."""
    xs, gs = xs[-(depth + 1):], gs[-(depth + 1):]
    if len(xs) < 2:
        return gs[-1]
    f = [g - x for g, x in zip(gs, xs, strict=True)]
    d_f = np.stack([b - a for a, b in zip(f[:-1], f[1:], strict=True)], axis=-1)  # (N, d, m)
    d_g = np.stack([b - a for a, b in zip(gs[:-1], gs[1:], strict=True)], axis=-1)
    normal = np.einsum("ndi,ndj->nij", d_f, d_f)
    m = normal.shape[-1]
    scale = np.trace(normal, axis1=1, axis2=2)[:, None, None]
    normal = normal + (1e-12 * scale + 1e-300) * np.eye(m)
    rhs = np.einsum("ndi,nd->ni", d_f, f[-1])
    gamma = np.linalg.solve(normal, rhs[..., None])[..., 0]
    return gs[-1] - np.einsum("ndi,ni->nd", d_g, gamma)
