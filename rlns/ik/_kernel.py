"""Compiled (numba) Levenberg-Marquardt polish of many IK starts at once.

Each start runs its own damped least-squares iteration on the pose error

    e = [p_target - p(q);  log(R_target R(q)^T)]      (world frame, metres and radians)

with the chain's analytic geometric Jacobian: for joint t with world axis ``z_t`` through
the point ``o_t``, column t is ``[z_t x (p - o_t); z_t]``. The step solves
``(J^T J + lambda I) dq = J^T e`` by Cholesky; a step that lowers ``|e|^2`` is taken and
``lambda`` shrinks (x 0.2), else ``lambda`` grows (x 8) and the step is tried again
(Levenberg-Marquardt). A start stops when both errors are below ``stop_tol``, when
``lambda`` exceeds ``LAMBDA_MAX`` (a local minimum of ``|e|``: the pose is not reached
from there), when ``|e|^2`` stalls (``STALL_*``) or after ``max_iter`` Jacobians. Near a solution ``log`` differs from the
linearised rotation error by O(|e|^2), so the convergence stays quadratic.

The chain is the one of :class:`rlns.problems.ik.chain.SerialChain`: joint placement
``(rot_t, trans_t)`` in the previous joint frame, unit axis ``axis_t``, the end frame
``(tool_R, tool_t)`` in the last joint frame; joint t is coordinate t of ``q``.
"""

from __future__ import annotations

import numba
import numpy as np

LAMBDA_START = 1e-3
LAMBDA_MIN = 1e-12
LAMBDA_MAX = 1e6
STEP_MAX = 1.0  # rad: a longer step is shortened to this (largest joint change)
STALL_ERROR = 1e-9  # a start this far (position m + rotation rad) from the pose ...
STALL_GAIN = 0.99  # ... whose |e|^2 falls by less than 1 % per Jacobian ...
STALL_STEPS = 5  # ... this many times in a row is abandoned (a local minimum, or a crawl
# between two solutions a few 0.01 rad apart near a singular pose: was 1e-3, and one such
# PUMA560 pose took 87 424 evaluations, 61 155 with 1e-9, coverage unchanged: docs/ik.md)
jit = numba.njit(cache=True, nogil=True)


@jit
def _pose(q, rot, trans, axes, tool_R, tool_t, Z, O, Re, pe):
    """End rotation ``Re`` and position ``pe`` of ``q``; ``Z[t]``, ``O[t]``: joint t's world
    axis and origin. The running rotation and position are scalars (registers)."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0
    px, py, pz = 0.0, 0.0, 0.0
    for t in range(q.shape[0]):
        tx, ty, tz = trans[t, 0], trans[t, 1], trans[t, 2]
        px += r00 * tx + r01 * ty + r02 * tz
        py += r10 * tx + r11 * ty + r12 * tz
        pz += r20 * tx + r21 * ty + r22 * tz
        O[t, 0], O[t, 1], O[t, 2] = px, py, pz
        # A = R rot[t]
        a00 = r00 * rot[t, 0, 0] + r01 * rot[t, 1, 0] + r02 * rot[t, 2, 0]
        a01 = r00 * rot[t, 0, 1] + r01 * rot[t, 1, 1] + r02 * rot[t, 2, 1]
        a02 = r00 * rot[t, 0, 2] + r01 * rot[t, 1, 2] + r02 * rot[t, 2, 2]
        a10 = r10 * rot[t, 0, 0] + r11 * rot[t, 1, 0] + r12 * rot[t, 2, 0]
        a11 = r10 * rot[t, 0, 1] + r11 * rot[t, 1, 1] + r12 * rot[t, 2, 1]
        a12 = r10 * rot[t, 0, 2] + r11 * rot[t, 1, 2] + r12 * rot[t, 2, 2]
        a20 = r20 * rot[t, 0, 0] + r21 * rot[t, 1, 0] + r22 * rot[t, 2, 0]
        a21 = r20 * rot[t, 0, 1] + r21 * rot[t, 1, 1] + r22 * rot[t, 2, 1]
        a22 = r20 * rot[t, 0, 2] + r21 * rot[t, 1, 2] + r22 * rot[t, 2, 2]
        x, y, z = axes[t, 0], axes[t, 1], axes[t, 2]
        Z[t, 0] = a00 * x + a01 * y + a02 * z
        Z[t, 1] = a10 * x + a11 * y + a12 * z
        Z[t, 2] = a20 * x + a21 * y + a22 * z
        c, s = np.cos(q[t]), np.sin(q[t])
        v = 1.0 - c
        b00, b01, b02 = c + x * x * v, x * y * v - z * s, x * z * v + y * s  # Rodrigues
        b10, b11, b12 = x * y * v + z * s, c + y * y * v, y * z * v - x * s
        b20, b21, b22 = x * z * v - y * s, y * z * v + x * s, c + z * z * v
        r00, r01, r02 = a00 * b00 + a01 * b10 + a02 * b20, a00 * b01 + a01 * b11 + a02 * b21, a00 * b02 + a01 * b12 + a02 * b22
        r10, r11, r12 = a10 * b00 + a11 * b10 + a12 * b20, a10 * b01 + a11 * b11 + a12 * b21, a10 * b02 + a11 * b12 + a12 * b22
        r20, r21, r22 = a20 * b00 + a21 * b10 + a22 * b20, a20 * b01 + a21 * b11 + a22 * b21, a20 * b02 + a21 * b12 + a22 * b22
    tx, ty, tz = tool_t[0], tool_t[1], tool_t[2]
    pe[0] = px + r00 * tx + r01 * ty + r02 * tz
    pe[1] = py + r10 * tx + r11 * ty + r12 * tz
    pe[2] = pz + r20 * tx + r21 * ty + r22 * tz
    for j in range(3):
        Re[0, j] = r00 * tool_R[0, j] + r01 * tool_R[1, j] + r02 * tool_R[2, j]
        Re[1, j] = r10 * tool_R[0, j] + r11 * tool_R[1, j] + r12 * tool_R[2, j]
        Re[2, j] = r20 * tool_R[0, j] + r21 * tool_R[1, j] + r22 * tool_R[2, j]


@jit
def _residual(Re, pe, Rt, pt, e, m):
    """``e`` = [position error; rotation vector of ``Rt Re^T``]; returns (|position error|,
    rotation angle). ``m`` is a 3x3 work array."""
    for i in range(3):
        e[i] = pt[i] - pe[i]
    for i in range(3):
        for j in range(3):
            m[i, j] = Rt[i, 0] * Re[j, 0] + Rt[i, 1] * Re[j, 1] + Rt[i, 2] * Re[j, 2]
    vx, vy, vz = m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]
    sin2 = np.sqrt(vx * vx + vy * vy + vz * vz)  # 2 sin(angle)
    angle = np.arctan2(0.5 * sin2, 0.5 * (m[0, 0] + m[1, 1] + m[2, 2] - 1.0))
    if angle < 1e-6:
        scale = 0.5
    elif sin2 > 1e-6:
        scale = angle / sin2
    else:  # angle near pi: the axis from the symmetric part (m + I) / 2 = axis axis^T
        k = 0
        for i in range(1, 3):
            if m[i, i] > m[k, k]:
                k = i
        norm = np.sqrt(max(0.5 * (m[k, k] + 1.0), 1e-300))
        for i in range(3):
            e[3 + i] = angle * (0.5 * (m[i, k] + m[k, i]) + (1.0 if i == k else 0.0)) / (2.0 * norm)
        return np.sqrt(e[0] ** 2 + e[1] ** 2 + e[2] ** 2), angle
    e[3], e[4], e[5] = scale * vx, scale * vy, scale * vz
    return np.sqrt(e[0] ** 2 + e[1] ** 2 + e[2] ** 2), angle


@jit
def _jacobian(Z, O, pe, J):
    for t in range(J.shape[1]):
        dx, dy, dz = pe[0] - O[t, 0], pe[1] - O[t, 1], pe[2] - O[t, 2]
        J[0, t] = Z[t, 1] * dz - Z[t, 2] * dy
        J[1, t] = Z[t, 2] * dx - Z[t, 0] * dz
        J[2, t] = Z[t, 0] * dy - Z[t, 1] * dx
        J[3, t], J[4, t], J[5, t] = Z[t, 0], Z[t, 1], Z[t, 2]


@jit
def _normal(J, e, N, g):
    """The normal matrix ``N = J^T J`` (lower triangle) and ``g = J^T e``, once per Jacobian."""
    n = J.shape[1]
    for a in range(n):
        s = 0.0
        for r in range(6):
            s += J[r, a] * e[r]
        g[a] = s
        for b in range(a + 1):
            s = 0.0
            for r in range(6):
                s += J[r, a] * J[r, b]
            N[a, b] = s


@jit
def _damped_step(N, g, lam, H, dq):
    """``dq = (N + lam I)^-1 g`` by Cholesky (``H`` the work matrix, lower triangle)."""
    n = N.shape[0]
    for a in range(n):  # H = L L^T, L in the lower triangle
        for b in range(a):
            s = N[a, b]
            for c in range(b):
                s -= H[a, c] * H[b, c]
            H[a, b] = s / H[b, b]
        s = N[a, a] + lam
        for c in range(a):
            s -= H[a, c] * H[a, c]
        H[a, a] = np.sqrt(max(s, 1e-300))
    for a in range(n):
        s = g[a]
        for c in range(a):
            s -= H[a, c] * dq[c]
        dq[a] = s / H[a, a]
    for a in range(n - 1, -1, -1):
        s = dq[a]
        for c in range(a + 1, n):
            s -= H[c, a] * dq[c]
        dq[a] = s / H[a, a]


@jit
def polish(starts, pose_of, Rt, pt, rot, trans, axes, tool_R, tool_t, max_iter, stop_tol, q_out, err_out, nfev_out):
    """Levenberg-Marquardt from every row of ``starts`` (s, n) towards the pose
    ``(Rt[pose_of[i]], pt[pose_of[i]])``; writes the end point ``q_out`` (s, n), its
    (position, rotation) errors ``err_out`` (s, 2) and the pose evaluations ``nfev_out``."""
    n = starts.shape[1]
    work, Rk, pk, q = np.empty((3, 3)), np.empty((3, 3)), np.empty(3), np.empty(n)
    Z, O, Z2, O2 = np.empty((n, 3)), np.empty((n, 3)), np.empty((n, 3)), np.empty((n, 3))
    Re, pe, Re2, pe2 = np.empty((3, 3)), np.empty(3), np.empty((3, 3)), np.empty(3)
    e, e2, J = np.empty(6), np.empty(6), np.empty((6, n))
    N, H, g, dq, trial = np.empty((n, n)), np.empty((n, n)), np.empty(n), np.empty(n), np.empty(n)
    for s in range(starts.shape[0]):
        k = pose_of[s]  # copied into work arrays: no array views (reference counts) in the loop
        for i in range(3):
            pk[i] = pt[k, i]
            for j in range(3):
                Rk[i, j] = Rt[k, i, j]
        for a in range(n):
            q[a] = starts[s, a]
        _pose(q, rot, trans, axes, tool_R, tool_t, Z, O, Re, pe)
        perr, rerr = _residual(Re, pe, Rk, pk, e, work)
        cost = perr * perr + rerr * rerr
        nfev, lam, slow = 1, LAMBDA_START, 0
        for _ in range(max_iter):
            if perr <= stop_tol and rerr <= stop_tol:
                break
            before = cost
            _jacobian(Z, O, pe, J)
            _normal(J, e, N, g)
            while lam <= LAMBDA_MAX:
                _damped_step(N, g, lam, H, dq)
                longest = 0.0
                for a in range(n):
                    longest = max(longest, abs(dq[a]))
                shrink = min(1.0, STEP_MAX / longest) if longest > 0.0 else 1.0
                for a in range(n):
                    trial[a] = q[a] + shrink * dq[a]
                _pose(trial, rot, trans, axes, tool_R, tool_t, Z2, O2, Re2, pe2)
                perr2, rerr2 = _residual(Re2, pe2, Rk, pk, e2, work)
                nfev += 1
                cost2 = perr2 * perr2 + rerr2 * rerr2
                if cost2 < cost:
                    q[:], Z[:], O[:], Re[:], pe[:], e[:] = trial, Z2, O2, Re2, pe2, e2
                    perr, rerr, cost = perr2, rerr2, cost2
                    lam = max(lam * 0.2, LAMBDA_MIN)
                    break
                lam *= 8.0
            if lam > LAMBDA_MAX:
                break
            slow = slow + 1 if cost > STALL_GAIN * before and perr + rerr > STALL_ERROR else 0
            if slow >= STALL_STEPS:
                break
        for a in range(n):
            q_out[s, a] = q[a]
        err_out[s, 0], err_out[s, 1] = perr, rerr
        nfev_out[s] = nfev


@jit
def jacobians(q, rot, trans, axes, tool_R, tool_t, out):
    """The geometric Jacobian (6, n) of every row of ``q`` (k, n) into ``out`` (k, 6, n)."""
    n = q.shape[1]
    Z, O = np.empty((n, 3)), np.empty((n, 3))
    Re, pe = np.empty((3, 3)), np.empty(3)
    for s in range(q.shape[0]):
        _pose(q[s], rot, trans, axes, tool_R, tool_t, Z, O, Re, pe)
        _jacobian(Z, O, pe, out[s])


@jit
def collect(q, err, pose_of, lower, upper, accept_tol, radius, known, known_err, hits, count, outside):
    """Add the converged rows of ``q`` to each pose's set of distinct solutions.

    A row counts when both errors are <= ``accept_tol``; it is shifted by whole turns to
    ``lower + [0, 2 pi)`` per joint and dropped (``outside[pose] += 1``) when a joint is
    then above ``upper``. Within ``radius`` (Euclidean norm of the joint differences
    wrapped to (-pi, pi]) of a known solution it is that solution (``hits`` += 1, kept if
    its error is lower); else it is appended (``known[pose, count[pose]]``). Returns the
    number of solutions added per pose; a pose whose ``known`` is full stops adding."""
    n = q.shape[1]
    added = np.zeros(known.shape[0], np.int64)
    row = np.empty(n)
    two_pi = 2.0 * np.pi
    for s in range(q.shape[0]):
        if err[s, 0] > accept_tol or err[s, 1] > accept_tol:
            continue
        k = pose_of[s]
        inside = True
        for a in range(n):
            row[a] = lower[a] + np.mod(q[s, a] - lower[a], two_pi)
            if row[a] > upper[a]:
                inside = False
        if not inside:
            outside[k] += 1
            continue
        match = -1
        for i in range(count[k]):
            d2 = 0.0
            for a in range(n):
                d = np.mod(row[a] - known[k, i, a] + np.pi, two_pi) - np.pi
                d2 += d * d
            if d2 <= radius * radius:
                match = i
                break
        score = err[s, 0] + err[s, 1]
        if match >= 0:
            hits[k, match] += 1
            if score < known_err[k, match, 0] + known_err[k, match, 1]:
                known[k, match] = row
                known_err[k, match, 0], known_err[k, match, 1] = err[s, 0], err[s, 1]
        elif count[k] < known.shape[1]:
            i = count[k]
            known[k, i] = row
            known_err[k, i, 0], known_err[k, i, 1] = err[s, 0], err[s, 1]
            hits[k, i] = 1
            count[k] += 1
            added[k] += 1
    return added
