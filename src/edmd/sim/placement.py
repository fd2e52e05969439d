"""Compiled helpers for building and checking initial states (O(N) with a cell grid).

`grid` is geometry.cell_grid(width, height): (ncx, ncy, cell width, cell height).
"""

import math

import numpy as np
from numba import njit


def placement_grid(n, grid):
    """The cell lists of random_sequential_addition: (head per cell, next per disk)."""
    ncx, ncy, _, _ = grid
    return -np.ones(ncx * ncy, np.int64), -np.ones(n, np.int64)


@njit(cache=True)
def random_sequential_addition(positions, width, height, grid, lo, walls, uniforms, head,
                               nxt, placed):
    """Place disks one by one at uniform random points, rejecting overlaps, after the
    `placed` already in `positions` (cell lists head, nxt from placement_grid).
    Returns how many disks are placed when the points run out (or all are)."""
    n = positions.shape[0]
    ncx, ncy, cw, ch = grid
    for k in range(uniforms.shape[0]):
        if placed == n:
            break
        x = lo + uniforms[k, 0] * (width - 2 * lo)
        y = lo + uniforms[k, 1] * (height - 2 * lo)
        cx = min(int(x / cw), ncx - 1)
        cy = min(int(y / ch), ncy - 1)
        ok = True
        for ddy in range(-1, 2):
            for ddx in range(-1, 2):
                kx = cx + ddx
                ky = cy + ddy
                if walls:
                    if kx < 0 or kx >= ncx or ky < 0 or ky >= ncy:
                        continue
                else:
                    kx %= ncx
                    ky %= ncy
                j = head[ky * ncx + kx]
                while j >= 0 and ok:
                    dx = x - positions[j, 0]
                    dy = y - positions[j, 1]
                    if not walls:
                        dx -= width * round(dx / width)
                        dy -= height * round(dy / height)
                    if dx * dx + dy * dy < 4.0:
                        ok = False
                    j = nxt[j]
        if ok:
            positions[placed, 0] = x
            positions[placed, 1] = y
            c = cy * ncx + cx
            nxt[placed] = head[c]
            head[c] = placed
            placed += 1
    return placed


@njit(cache=True)
def first_overlap(positions, width, height, grid, periodic, min_distance):
    """First pair (i, j) closer than min_distance; (i, -1) for a disk outside the box
    (walls: centres must lie in [1, L - 1]); (-1, -1) if none."""
    n = positions.shape[0]
    tol = 1.0 - 0.5 * min_distance  # the same relative slack as for pairs
    ncx, ncy, cw, ch = grid
    head = -np.ones(ncx * ncy, np.int64)
    nxt = -np.ones(n, np.int64)
    for i in range(n):
        x = positions[i, 0]
        y = positions[i, 1]
        if periodic:
            x %= width
            y %= height
        elif not (1.0 - tol <= x <= width - 1.0 + tol and 1.0 - tol <= y <= height - 1.0 + tol):
            return i, -1
        cx = min(max(int(x / cw), 0), ncx - 1)
        cy = min(max(int(y / ch), 0), ncy - 1)
        for ddy in range(-1, 2):
            for ddx in range(-1, 2):
                kx = cx + ddx
                ky = cy + ddy
                if periodic:
                    kx %= ncx
                    ky %= ncy
                elif kx < 0 or kx >= ncx or ky < 0 or ky >= ncy:
                    continue
                j = head[ky * ncx + kx]
                while j >= 0:
                    dx = positions[i, 0] - positions[j, 0]
                    dy = positions[i, 1] - positions[j, 1]
                    if periodic:
                        dx -= width * round(dx / width)
                        dy -= height * round(dy / height)
                    if math.sqrt(dx * dx + dy * dy) < min_distance:
                        return j, i
                    j = nxt[j]
        c = cy * ncx + cx
        nxt[i] = head[c]
        head[c] = i
    return -1, -1
