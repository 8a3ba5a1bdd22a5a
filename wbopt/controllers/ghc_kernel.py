"""Compiled (numba) pieces of the Generalized Hierarchical Control QP (Liu, Tan & Padois 2016).

`generalized_projectors` builds P_i = I − Bᵀ A B for every task; `ghc_qp` writes the dense
QP in the form ½ χᵀ H χ + gᵀ χ, E χ = e, of the decision vector χ = [τ; q̈_1 … q̈_k].
Both run once per control step; the tasks stay Python objects that give J and b.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def generalized_projectors(A, rows, alpha, tol):
    """P_i = I − Σ_r a_r β_r β_rᵀ for every task i (shape (k, n, n)).

    A stacks the tasks' Jacobians (task j owns rows[j]:rows[j+1]); alpha[i, j] ∈ [0, 1] is how
    strongly task i is projected into the null space of task j (alpha[i, i] is ignored). The
    other tasks' rows are taken in decreasing alpha (ties keep task order), orthonormalized one
    by one with (modified) Gram–Schmidt — a row whose residual norm is ≤ tol is dropped — and
    each orthonormal row β_r keeps the alpha a_r of the row it came from. Scalar loops on
    preallocated arrays (numpy's small products would allocate on every call).
    """
    k, n = rows.shape[0] - 1, A.shape[1]
    P = np.zeros((k, n, n))
    basis = np.empty((A.shape[0], n))
    r = np.empty(n)
    order = np.empty(k, dtype=np.int64)
    for i in range(k):
        m = 0  # the other tasks by decreasing alpha[i, j], stable (insertion sort: k is small)
        for j in range(k):
            if j == i:
                continue
            pos = m
            while pos > 0 and alpha[i, order[pos - 1]] < alpha[i, j]:
                order[pos] = order[pos - 1]
                pos -= 1
            order[pos] = j
            m += 1
        for a in range(n):
            P[i, a, a] = 1.0
        nb = 0
        for oi in range(m):
            j = order[oi]
            weight = alpha[i, j]
            for row in range(rows[j], rows[j + 1]):
                for a in range(n):
                    r[a] = A[row, a]
                for s_ in range(nb):
                    dot = 0.0
                    for a in range(n):
                        dot += basis[s_, a] * r[a]
                    for a in range(n):
                        r[a] -= dot * basis[s_, a]
                norm = 0.0
                for a in range(n):
                    norm += r[a] * r[a]
                norm = np.sqrt(norm)
                if norm <= tol:
                    continue
                for a in range(n):
                    basis[nb, a] = r[a] / norm
                if weight != 0.0:
                    for a in range(n):
                        for c in range(n):
                            P[i, a, c] -= weight * basis[nb, a] * basis[nb, c]
                nb += 1
    return P


@njit(cache=True)
def ghc_qp(M, nle, A, b, rows, P, reg, reg_tau):
    """Dense QP of the GHC, χ = [τ; q̈_1 … q̈_k] (n (k + 1) values).

    cost  Σ_j ‖J_j q̈_j − b_j‖² + reg_tau ‖τ‖² + reg Σ_j ‖q̈_j‖²  (b_j already holds −J̇_j q̇),
          halved: H = blockdiag(reg_tau I, J_1ᵀJ_1 + reg I, …), g = [0; −J_1ᵀ b_1; …];
    equality  τ − M Σ_i P_i q̈_i = C q̇ + g(q)  (E χ = e, e = nle).
    """
    k, n = rows.shape[0] - 1, M.shape[0]
    size = n * (k + 1)
    H = np.zeros((size, size))
    g = np.zeros(size)
    E = np.zeros((n, size))
    for c in range(size):
        H[c, c] = reg_tau if c < n else reg
    for c in range(n):
        E[c, c] = 1.0
    for j in range(k):
        o = n * (j + 1)
        for row in range(rows[j], rows[j + 1]):
            for a in range(n):
                Ja = A[row, a]
                g[o + a] -= Ja * b[row]
                for c in range(n):
                    H[o + a, o + c] += Ja * A[row, c]
        for a in range(n):
            for c in range(n):
                s = 0.0
                for m in range(n):
                    s += M[a, m] * P[j, m, c]
                E[a, o + c] = -s
    return H, g, E, nle.copy()


@njit(cache=True)
def joint_acceleration(P, x, n):
    """q̈ = Σ_i P_i q̈_i from the QP solution x = [τ; q̈_1 … q̈_k]."""
    qdd = np.zeros(n)
    for i in range(P.shape[0]):
        qdd += P[i] @ x[n * (i + 1):n * (i + 2)]
    return qdd
