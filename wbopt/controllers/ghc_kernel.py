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
    each orthonormal row β_r keeps the alpha a_r of the row it came from.
    """
    k, n = rows.shape[0] - 1, A.shape[1]
    P = np.empty((k, n, n))
    basis = np.empty((A.shape[0], n))
    r = np.empty(n)
    for i in range(k):
        others = np.array([j for j in range(k) if j != i], dtype=np.int64)
        order = others[np.argsort(-alpha[i, others], kind="mergesort")]
        P[i] = np.eye(n)
        m = 0
        for j in order:
            a = alpha[i, j]
            for row in range(rows[j], rows[j + 1]):
                r[:] = A[row]
                for s in range(m):
                    r -= (basis[s] @ r) * basis[s]
                norm = np.sqrt(r @ r)
                if norm <= tol:
                    continue
                basis[m] = r / norm
                if a != 0.0:
                    P[i] -= a * np.outer(basis[m], basis[m])
                m += 1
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
        J = A[rows[j]:rows[j + 1]]
        o = n * (j + 1)
        H[o:o + n, o:o + n] += J.T @ J
        g[o:o + n] = -(J.T @ b[rows[j]:rows[j + 1]])
        E[:, o:o + n] = -(M @ P[j])
    return H, g, E, nle.copy()


@njit(cache=True)
def joint_acceleration(P, x, n):
    """q̈ = Σ_i P_i q̈_i from the QP solution x = [τ; q̈_1 … q̈_k]."""
    qdd = np.zeros(n)
    for i in range(P.shape[0]):
        qdd += P[i] @ x[n * (i + 1):n * (i + 2)]
    return qdd
