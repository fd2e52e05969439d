"""The event loop and everything it calls, compiled by numba.

All hot kernels live in this one module on purpose: numba's on-disk cache checks only the
source file of the function it compiled, so a kernel calling an edited function in another
file would silently run the stale machine code.

The algorithm (one predicted event per disk, as in Rapaport's and Smallenburg's codes):
- each disk i holds its earliest predicted event (collision with j, wall hit, or crossing
  into a neighbouring cell) in its DISK record, the event's time in `etime`;
- the event queue gives the earliest event in O(1) and is updated in O(log N) when a
  disk's event changes: a tournament tree (default) or a binary heap, both ordered by
  (time, disk index), so both pop exactly the same sequence of events;
- a collision prediction stores the partner's collision counter; if the partner collided
  since, the event is stale and the disk re-predicts at that moment (any earlier event of
  it with a changed partner was found by that partner itself);
- disks are moved lazily: (x, y) of a DISK row is the position at the row's local time t;
- a disk's possible partners are found by one of three searches, chosen per state by
  geometry.neighbour_search: the 3x3 block of cells ("block"), the same with cell crossings
  that search only the cells they bring in ("strip", predict_crossed), or neighbour lists
  with a shell ("lists", predict_listed).

Notation (docs/model.md): g = v_i - v_j, n the unit vector from i to j, r the normal and e the
tangential restitution. Radius a = 1, so contact distance sigma = 2.
"""

import math
from collections import namedtuple

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic

RADIUS = 1.0
SIGMA2 = 4.0  # squared contact distance (2a)^2
TINY = 1e-300  # floor of the contact-time denominator (only a miss can reach it)

# Event kinds.
COLLISION = 0
WALL = 1
CELL = 2
NO_EVENT = 3
SHELL = 4  # neighbour lists: the disk leaves its shell (its list is rebuilt)
# Directions for walls and cell crossings.
LEFT, RIGHT, BOTTOM, TOP = 0, 1, 2, 3

# Why run_segment returned.
DONE = 0  # reached the requested step
LOG_DROP = 1  # energy fell enough that velocities should be renormalised
STALLED = 2  # too many consecutive events without time advancing (jammed or collapsing)
NO_EVENTS = 3  # no disk will ever move into anything (e.g. all velocities zero)
NO_PROGRESS = 4  # many events but no step (e.g. a single disk with count_walls off)
CELL_FULL = 5  # more disk centres in one cell than it can hold: the disks overlap
LIST_FULL = 6  # more neighbours than a list holds: the disks overlap

# Cell grid: row c of the int32 array `cells` is [count, member, ..., member], with room
# for cell_capacity(...) members. A prediction copies the 3x3 block's rows into the
# scratch list `near` (of near_size(capacity)) and advances by each count, so no branch
# depends on how many disks a cell holds (with linked lists every cell's loop exit was a
# coin flip the CPU mispredicted; gathering made N = 256 12% faster).
def cell_capacity(cw, ch):
    """Most non-overlapping disk centres a cw x ch cell can hold, with a margin for
    round-off at contact. Two centres in a square of side below sqrt(2) a are closer than
    2a, so a grid of such squares over the cell bounds the count (4 in cells narrower than
    2 sqrt(2) a, the usual case, and a short row keeps the grid small at large N); in large
    cells the disks' area is the tighter bound: they lie in the cell grown by a on each
    side, so count < (cw + 2a)(ch + 2a) / (pi a^2)."""
    square = math.sqrt(2.0) * (1.0 - 1e-6)
    squares = (int(cw / square) + 1) * (int(ch / square) + 1)
    area = int((cw + 2.0 + 1e-6) * (ch + 2.0 + 1e-6) / math.pi)
    return min(squares, area)


def near_size(capacity):
    """Length of `near`: the 3x3 block's members; a prediction copies 4 slots of each row
    at once, so the ninth copy may write past the last member."""
    return 9 * capacity


# Memory layout: array-of-structs records, one cache line per disk. Predicting a disk reads
# every neighbour's position, velocity and local time: with one array per quantity that
# was three or four cache lines per neighbour (the cost at large N), here it is one.
# Numba compiles record fields to constant offsets, so indexing needs no stride arithmetic.
# One line only if the array starts on one: the engine allocates it aligned.
DISK = np.dtype([
    ("x", np.float64), ("y", np.float64),  # position at the disk's local time t
    ("vx", np.float64), ("vy", np.float64),
    ("t", np.float64),  # local time (disks are moved lazily)
    # Velocity changes so far: a partner's prediction is stale if this changed. int32 wraps
    # after 2^32 changes, which only matters if exactly 2^32 happen between two looks.
    ("count", np.int32),
    # The disk's one predicted event (its time is etime[i], where the queue reads it):
    # kind, and the partner disk (COLLISION) or the side (WALL, CELL).
    ("partner", np.int32),
    ("pcount", np.int32),  # the partner's count when predicted
    ("cx", np.int32), ("cy", np.int32),  # cell column and row (no division to find them)
    ("slot", np.int16),  # column of the disk in its cell's row of `cells`
    ("kind", np.int16),
])
# Strip scheme only (see predict_crossed): a disk's earliest collision found since its last
# full prediction, beside its event (which may be a cell exit): absolute time, partner and
# the partner's count then.
CANDIDATE = np.dtype([("time", np.float64), ("partner", np.int32), ("pcount", np.int32)])
# A row of the event queue: (time, disk), ordered by time with ties to the lower disk.
NODE = np.dtype([("time", np.float64), ("disk", np.int64)])

# Event-queue designs (slot 4 of the grid array). Measured in bench.queue_comparison: the
# tree is faster (its replay is branch-free; a heap's sift is not), so it is the default.
TREE = 0
HEAP = 1
QUEUES = {"tree": TREE, "heap": HEAP}

# Slots of the float64 "clock" array.
C_TIME = 0  # current time, in the current velocity unit, since the last renormalisation
C_ENERGY = 1  # running kinetic energy in the current unit
C_ENERGY_COMP = 2  # Kahan compensation of C_ENERGY
C_LOG_UNIT = 3  # physical velocity = stored velocity * exp(log_unit)
C_VIRIAL = 4  # sum of sigma * |normal impulse|, current unit
C_ELAPSED = 5  # physical time elapsed before this segment, current unit
C_WALL_IMPULSE = 6  # 4 slots: left, right, bottom, top
C_LOG_STOP_ENERGY = 10  # E below this (current unit) ends the segment with LOG_DROP
C_RESUM_BELOW = 11  # E below this: re-sum E from the velocities (see run_segment)
C_STALL_FROM = 12  # the stall and idle detectors' state, kept across kernel calls
C_STALL_SPAN = 13
C_STALL_EVENTS = 14
C_IDLE_EVENTS = 15
# Rough disks only: running rotational energy (current unit), its Kahan compensation, and
# the level below which it is re-summed from the angular velocities.
C_ENERGY_ROT = 16
C_ENERGY_ROT_COMP = 17
C_ROT_RESUM_BELOW = 18
CLOCK_SIZE = 19
RESUM_FACTOR = math.exp(-1.0)
IDLE_LEAK = 10000
STALL_SPAN = 1e-12
# Software prefetching pays once the state outgrows the L2 cache (~100 bytes per disk
# against 2-4 MB); below that it is only extra instructions (-3% at N = 256).
PREFETCH_FROM_N = 32768
# Events are pipelined: while one is processed, the cache misses of the likely next two
# are started in three waves, each once the previous one has arrived: the record of the
# event after next; the next one's cells, partner and queue path; then its neighbours.
# The two disks are read off the tree's upper levels only (cached), ignoring sibling
# subtrees of fewer than 2^RUNNER_SKIP leaves: at N = 10^6 the guesses are right 91% and
# 84% of the time, and a wrong guess costs only the wasted loads.
RUNNER_SKIP = 8
PREFETCH_LEVELS = 8  # queue levels prefetched per event (the upper ones stay cached)

# Slots of the int64 "tally" array.
T_STEP = 0  # n_col: disk-disk collisions (plus wall hits if count_walls)
T_DISK = 1
T_WALL = 2
T_CELL = 3
T_EVENTS = 4  # processed events (stale predictions excluded)
T_RENORM = 5
T_LAST_I = 6  # the disks of the last event (for error messages)
T_LAST_J = 7
T_STALE = 8  # popped predictions whose partner had changed course (re-predicted)
T_REBUILD = 9  # neighbour lists rebuilt (a disk left its shell)
TALLY_SIZE = 10

# Slots of the int64 "grid" array: ncx, ncy, periodic (read by geometry_of), count_walls,
# queue design. Slots of the float64 "box" array: width, height, cell width, cell height
# (geometry_of), then the fields of Rule in its order (rule_of). The kernels read them
# through these two functions and the names below only.
G_COUNT_WALLS = 3
G_QUEUE = 4
B_RULE = 4
B_SHELL = 9  # neighbour lists: the shell radius (0: no lists)

# The kernels' arguments: a few named tuples of arrays. numba passes a tuple's members as
# separate arguments, so a field costs what a positional array did (same speed, measured:
# docs/performance.md, "The event loop restructured"). The engine fills each from its
# attributes of the same names (Simulation.pack), so one more per-disk array is one more
# name in State.
# State: the DISK records, each disk's event time (padded to whole groups), the time of its
# last disk-disk collision (TC model), its periodic image counts, and (rough disks) its
# spin a*w in the velocity unit of vx, vy (a = 1), kept outside the DISK record (exactly one
# cache line) and scaled with the velocities by the renormalisation; length 0 selects the
# paper's non-rotating rule; and (strip scheme) each disk's CANDIDATE collision, length 0
# with the block scheme; and (list scheme) each disk's neighbour list and shell centre,
# length 0 otherwise (see "neighbour lists" below).
State = namedtuple("State", ["disks", "event_times", "last_collision", "image", "spin",
                             "candidate", "lists", "centre"])
Space = namedtuple("Space", ["box", "grid", "cells", "near"])  # the box and its cell grid
Queue = namedtuple("Queue", ["tree", "qslot", "leaf_base"])  # rows of either design
Ledger = namedtuple("Ledger", ["clock", "tally"])
Record = namedtuple("Record", ["obs", "log_e", "snap_pos", "snap_vel", "snap_unit",
                               "snap_log_e", "trace_disks", "trace_vel", "trace_unit",
                               "pairs", "log_e_rot", "snap_spin"])
# Rough disks record log_e_rot (the rotational part of log E, at the stride of log_e) and
# snap_spin (beside snap_vel); both have length 0 otherwise.
# The box and its grid as scalars for predict, which the caller keeps in registers (loads
# from the box/grid arrays could not be hoisted past the stores into the state arrays).
Geometry = namedtuple("Geometry", ["width", "height", "cw", "ch", "ncx", "ncy", "periodic",
                                   "shell"])
# The collision rule's parameters (RunSpec's names; docs/model.md: e, r, tc, kappa, beta),
# in their box slots' order: tangential and normal restitution, the TC model's duration
# (0: off), the moment of inertia I / (m a^2) (0: disks do not rotate) and the roughness.
Rule = namedtuple("Rule", ["tangential_restitution", "normal_restitution", "tc_duration",
                           "moment_of_inertia", "roughness"])


# --------------------------------------------------------------------- prefetch
@intrinsic
def prefetch(typingctx, arr, idx):
    """Ask the CPU to start loading arr[idx] (a 2-d array: arr[idx, 0]) into cache; no
    effect on results. At large N each neighbour's record is a cache miss; issuing all of
    them before the first is used overlaps their latencies instead of paying them in turn."""
    if not isinstance(arr, types.Array) or arr.ndim > 2 or not isinstance(idx, types.Integer):
        return None

    def codegen(context, builder, signature, args):
        aryty = signature.args[0]
        ary = context.make_array(aryty)(context, builder, args[0])
        index = [args[1]] + [context.get_constant(types.intp, 0)] * (aryty.ndim - 1)
        ptr = cgutils.get_item_pointer(context, builder, aryty, ary, index, wraparound=False)
        i8p = ir.IntType(8).as_pointer()
        i32 = ir.IntType(32)
        fnty = ir.FunctionType(ir.VoidType(), [i8p, i32, i32, i32])
        fn = cgutils.get_or_insert_function(builder.module, fnty, "llvm.prefetch.p0")
        builder.call(fn, [builder.bitcast(ptr, i8p), i32(0), i32(3), i32(1)])  # read, keep
        return context.get_dummy_value()

    return types.void(arr, idx), codegen


@intrinsic
def fma(typingctx, a, b, c):
    """a * b + c rounded once (llvm.fma: one instruction where the CPU has FMA)."""
    if not all(isinstance(x, types.Float) for x in (a, b, c)):
        return None

    def codegen(context, builder, signature, args):
        f64 = ir.DoubleType()
        fnty = ir.FunctionType(f64, [f64, f64, f64])
        return builder.call(cgutils.get_or_insert_function(builder.module, fnty,
                                                           "llvm.fma.f64"), args)

    return types.float64(types.float64, types.float64, types.float64), codegen


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def prefetch_block(cells, cx, cy, ncx, ncy):
    """Prefetch the rows of the 3x3 block of cells around (cx, cy): each row's three
    cells are contiguous, so its first and last cell cover it."""
    for ky in range(max(cy - 1, 0), min(cy + 2, ncy)):
        prefetch(cells, ky * ncx + max(cx - 1, 0))
        prefetch(cells, ky * ncx + min(cx + 1, ncx - 1))


# --------------------------------------------------------------------- collision rule
@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def collide(d, i, j, nx, ny, e, r):
    """Apply the collision rule to disks i, j (rows of the DISK array d) with unit normal n
    (from i to j).

    v_i' = v_i - (1+r)/2 g_n - (1-e)/2 g_t,  v_j' = v_j + (same): momentum is conserved
    exactly. Returns (energy lost, normal approach speed g.n).
    """
    gx = d[i].vx - d[j].vx
    gy = d[i].vy - d[j].vy
    gn = gx * nx + gy * ny
    gnx = gn * nx
    gny = gn * ny
    gtx = gx - gnx
    gty = gy - gny
    cn = 0.5 * (1.0 + r)
    ct = 0.5 * (1.0 - e)
    dvx = cn * gnx + ct * gtx
    dvy = cn * gny + ct * gty
    d[i].vx -= dvx
    d[i].vy -= dvy
    d[j].vx += dvx
    d[j].vy += dvy
    loss = 0.25 * (1.0 - r * r) * gn * gn + 0.25 * (1.0 - e * e) * (gtx * gtx + gty * gty)
    return loss, gn


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def collide_rough(d, spin, i, j, nx, ny, alpha, beta, kappa):
    """Rough disks (docs/model.md, "Rough disks that rotate"): the contact points' relative
    velocity g_c = g + a (w_i + w_j) t, t = z x n = (-n_y, n_x), has its normal part reversed
    with restitution alpha and its tangential part g_ct turned into -beta g_ct. With m = 1
    and u = a w (`spin`), the impulse on i is J = -(1+alpha)/2 g_n n - eta g_ct t, on j -J,
    eta = kappa (1+beta) / (2 (1+kappa)), and both spins change by J_t / kappa. Conserves
    momentum and angular momentum about the contact point.

    Written in the same operation order as `collide`, so beta = -1 (eta = 0) gives bit for
    bit the smooth-disk velocities. Returns (energy lost, g.n, change of rotational energy).
    """
    tx = -ny
    ty = nx
    ui = spin[i]
    uj = spin[j]
    gx = d[i].vx - d[j].vx
    gy = d[i].vy - d[j].vy
    gn = gx * nx + gy * ny
    gnx = gn * nx
    gny = gn * ny
    gct = gx * tx + gy * ty + (ui + uj)
    eta = kappa * (1.0 + beta) / (2.0 * (1.0 + kappa))
    cn = 0.5 * (1.0 + alpha)
    jt = eta * gct  # minus the tangential impulse on i
    dvx = cn * gnx + jt * tx
    dvy = cn * gny + jt * ty
    d[i].vx -= dvx
    d[i].vy -= dvy
    d[j].vx += dvx
    d[j].vy += dvy
    du = jt / kappa
    spin[i] = ui - du
    spin[j] = uj - du
    rot_gain = 0.5 * kappa * ((spin[i] * spin[i] - ui * ui) + (spin[j] * spin[j] - uj * uj))
    loss = (0.25 * (1.0 - alpha * alpha) * gn * gn
            + 0.25 * kappa / (1.0 + kappa) * (1.0 - beta * beta) * gct * gct)
    return loss, gn, rot_gain


# --------------------------------------------------------------------- prediction
@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def pair_time(dx, dy, dvx, dvy):
    """Time until two disks at separation (dx, dy) = r_i - r_j touch; inf if never.

    A pair collides only while approaching (b < 0). The stable root c / (-b + sqrt(D))
    avoids cancellation for near-grazing pairs. Round-off policy: an approaching pair that
    already overlaps (c <= 0) collides now (dt = 0); the collision makes it recede, so this
    can neither tunnel nor loop.

    Branch-free: whether a neighbour approaches is a coin flip the branch predictor loses
    half the time, so the root is computed for every pair (with a denominator that is never
    0) and a miss adds inf; written as arithmetic so the compiler cannot turn it back into
    branches. For hits (b < 0, D > 0) this is bit for bit the root above, or 0 if c <= 0.

    The sums of products are fused multiply-adds (kernels.fma: rounded once, the same on
    every CPU), as are the neighbours' moves to now at the call sites: 1.055x with the
    lists at 0.72, 1.015-1.017x with cells.
    """
    b = fma(dx, dvx, dy * dvy)
    c = fma(dx, dx, dy * dy) - SIGMA2
    a = fma(dvx, dvx, dvy * dvy)
    disc = fma(b, b, -(a * c))
    root = c / max(abs(b) + math.sqrt(abs(disc)), TINY)
    miss = 0.0 if (b < 0.0) & (disc > 0.0) else np.inf
    return max(root, 0.0) + miss


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def gather_block(cells, near, cx, cy, ncx, ncy):
    """Copy the members of the 3x3 block around cell (cx, cy) into `near` (cells beyond a
    wall are skipped) and return their number: the first 4 slots of each cell's row copied
    whole and the fill advanced by its count, so the only data-dependent loop exit is the
    last one. Cells wider than 2 sqrt(2) a have more slots but, in a gas dilute enough for
    them, rarely more than 4 members: any further ones follow in a second pass (a per-row
    loop for them made a prediction 8% slower)."""
    nb = 0
    if cells.shape[1] == 5:  # 4 slots (cells narrower than 2 sqrt(2) a): the whole row
        for ky in range(max(cy - 1, 0), min(cy + 2, ncy)):
            for kx in range(max(cx - 1, 0), min(cx + 2, ncx)):
                row = ky * ncx + kx
                for s in range(4):
                    near[nb + s] = cells[row, 1 + s]
                nb += cells[row, 0]
    else:
        most = 0
        for ky in range(max(cy - 1, 0), min(cy + 2, ncy)):
            for kx in range(max(cx - 1, 0), min(cx + 2, ncx)):
                row = ky * ncx + kx
                for s in range(4):
                    near[nb + s] = cells[row, 1 + s]
                count = cells[row, 0]
                nb += min(count, 4)
                most = max(most, count)
        if most > 4:
            for ky in range(max(cy - 1, 0), min(cy + 2, ncy)):
                for kx in range(max(cx - 1, 0), min(cx + 2, ncx)):
                    row = ky * ncx + kx
                    for s in range(4, cells[row, 0]):
                        near[nb] = cells[row, 1 + s]
                        nb += 1
    return nb


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def nearest_in_block(t, x, y, vx, vy, d, cells, near, cx, cy, ncx, ncy, best, kind, partner):
    """Earliest collision with the members of the 3x3 block around cell (cx, cy), no
    periodic image involved (cells beyond a wall are skipped)."""
    nb = gather_block(cells, near, cx, cy, ncx, ncy)
    if d.shape[0] >= PREFETCH_FROM_N:
        for k in range(nb):
            prefetch(d, near[k])
    # The disk itself is among them: lag 0, dx = dy = dv = 0, so b = 0 and it is a miss.
    for k in range(nb):
        j = near[k]
        lag = t - d[j].t
        dx = x - fma(d[j].vx, lag, d[j].x)
        dy = y - fma(d[j].vy, lag, d[j].y)
        dt = pair_time(dx, dy, vx - d[j].vx, vy - d[j].vy)
        if dt < best:
            best, kind, partner = dt, COLLISION, j
    return best, kind, partner


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def neighbour_cell(k, nc, periodic):
    """Cell index k (one beyond the grid at most) along one axis: its index in the grid,
    the image (-1, 0, 1 box lengths) that puts it beside, and whether it exists (beyond a
    wall it does not)."""
    if periodic != 0:
        if k < 0:
            return k + nc, -1, True
        if k >= nc:
            return k - nc, 1, True
    return k, 0, (k >= 0) & (k < nc)


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def nearest_across_seam(i, t, x, y, vx, vy, d, cells, cx, cy, width, height, ncx, ncy,
                        best, kind, partner):
    """The same for a disk in the outermost ring of cells of a periodic box: neighbour
    cells across the seam are periodic images, shifted by a box length."""
    for ddy in range(-1, 2):
        ky, image_y, _ = neighbour_cell(cy + ddy, ncy, 1)
        shift_y = image_y * height
        for ddx in range(-1, 2):
            kx, image_x, _ = neighbour_cell(cx + ddx, ncx, 1)
            shift_x = image_x * width
            row = ky * ncx + kx
            for s in range(1, cells[row, 0] + 1):
                j = cells[row, s]
                if j != i:
                    lag = t - d[j].t
                    dx = x - (fma(d[j].vx, lag, d[j].x) + shift_x)
                    dy = y - (fma(d[j].vy, lag, d[j].y) + shift_y)
                    dt = pair_time(dx, dy, vx - d[j].vx, vy - d[j].vy)
                    if dt < best:
                        best, kind, partner = dt, COLLISION, j
    return best, kind, partner


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def exit_time(p, v, c, nc, size, cell_size, periodic, low_side, high_side):
    """Along one axis: (time, kind, side) of leaving cell c at speed v, or of hitting the
    wall if c is an outermost cell of a walled box; (inf, NO_EVENT, -1) if v = 0.
    Branch-free: the sign of v is a coin flip the branch predictor would lose."""
    up = v > 0.0
    wall = (periodic == 0) & ((c == nc - 1) if up else (c == 0))
    edge_cell = (c + 1) * cell_size if up else c * cell_size
    edge_wall = size - RADIUS if up else RADIUS
    dt = max(((edge_wall if wall else edge_cell) - p) / v, 0.0)
    moving = v != 0.0
    return ((dt if moving else np.inf), ((WALL if wall else CELL) if moving else NO_EVENT),
            ((high_side if up else low_side) if moving else -1))


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def cell_exit(i, d, geo):
    """(time, kind, side) of disk i leaving its cell, or of its wall hit in an outermost
    cell of a walled box. A disk slightly outside its cell by round-off gets dt = 0 and
    crosses at once. Ties go to x."""
    best, kind, side = exit_time(d[i].x, d[i].vx, np.int64(d[i].cx), geo.ncx, geo.width,
                                 geo.cw, geo.periodic, LEFT, RIGHT)
    dt, k, s = exit_time(d[i].y, d[i].vy, np.int64(d[i].cy), geo.ncy, geo.height, geo.ch,
                         geo.periodic, BOTTOM, TOP)
    if dt < best:
        best, kind, side = dt, k, s
    return best, kind, side


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def geometry_of(space):
    box, grid = space.box, space.grid
    return Geometry(box[0], box[1], box[2], box[3], grid[0], grid[1], grid[2], box[B_SHELL])


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def rule_of(space):
    box = space.box
    return Rule(box[B_RULE], box[B_RULE + 1], box[B_RULE + 2], box[B_RULE + 3],
                box[B_RULE + 4])


# Not inlined: with five call sites, inlining it into each made the kernels take 28 s
# instead of 8 s to compile, for no measurable speed.
@njit(cache=True, error_model="numpy", _nrt=False)
def predict(i, t, d, etime, cells, near, geo, cand):
    """Find disk i's earliest event after time t (disk i must be at time t). With the strip
    scheme (`cand` of length N) the earliest collision is also kept in cand[i], exits
    apart, for predict_crossed. With neighbour lists (`lists` of length N): predict_listed."""
    width, height = geo.width, geo.height
    ncx, ncy, periodic = geo.ncx, geo.ncy, geo.periodic
    x = d[i].x
    y = d[i].y
    vx = d[i].vx
    vy = d[i].vy
    cx = np.int64(d[i].cx)
    cy = np.int64(d[i].cy)
    best, kind, partner = cell_exit(i, d, geo)

    # Collisions with disks in the 3x3 block of cells (cells are at least one diameter).
    # Strip scheme: searched from inf, then compared with the exits (the same winner and
    # ties: a collision wins only if strictly earlier).
    strip = cand.shape[0] > 0
    cb = np.inf if strip else best
    ck = NO_EVENT if strip else kind
    cp = i if strip else partner  # no candidate: i itself, whose count cannot go stale
    if periodic != 0 and (cx == 0 or cx == ncx - 1 or cy == 0 or cy == ncy - 1):
        cb, ck, cp = nearest_across_seam(i, t, x, y, vx, vy, d, cells, cx, cy, width,
                                         height, ncx, ncy, cb, ck, cp)
    else:
        cb, ck, cp = nearest_in_block(t, x, y, vx, vy, d, cells, near, cx, cy, ncx, ncy,
                                      cb, ck, cp)
    store_block_event(i, t, best, kind, partner, cb, ck, cp, strip, d, etime, cand)


@njit(cache=True, error_model="numpy", _nrt=False)
def predict_strip_pair(i, j, t, d, etime, cells, near, geo, cand):
    """Strip scheme: predict for both disks of a collision. When they share a cell away
    from the seam, their blocks are one: it is gathered once and each member's position
    and velocity serve both disks (the same events, bit for bit, as two predictions)."""
    cx = np.int64(d[i].cx)
    cy = np.int64(d[i].cy)
    ncx, ncy = geo.ncx, geo.ncy
    seam = geo.periodic != 0 and (cx == 0 or cx == ncx - 1 or cy == 0 or cy == ncy - 1)
    if seam or d[j].cx != cx or d[j].cy != cy:
        predict(i, t, d, etime, cells, near, geo, cand)
        predict(j, t, d, etime, cells, near, geo, cand)
        return
    bi, ki, pi = cell_exit(i, d, geo)
    bj, kj, pj = cell_exit(j, d, geo)
    xi, yi, vxi, vyi = d[i].x, d[i].y, d[i].vx, d[i].vy
    xj, yj, vxj, vyj = d[j].x, d[j].y, d[j].vx, d[j].vy
    ci, cpi = np.inf, i  # as predict's strip branch: collisions searched from inf
    cj, cpj = np.inf, j
    for k in range(gather_block(cells, near, cx, cy, ncx, ncy)):
        m = near[k]
        lag = t - d[m].t
        xm = fma(d[m].vx, lag, d[m].x)
        ym = fma(d[m].vy, lag, d[m].y)
        dt = pair_time(xi - xm, yi - ym, vxi - d[m].vx, vyi - d[m].vy)
        if dt < ci:
            ci, cpi = dt, m
        dt = pair_time(xj - xm, yj - ym, vxj - d[m].vx, vyj - d[m].vy)
        if dt < cj:
            cj, cpj = dt, m
    store_block_event(i, t, bi, ki, pi, ci, COLLISION, cpi, True, d, etime, cand)
    store_block_event(j, t, bj, kj, pj, cj, COLLISION, cpj, True, d, etime, cand)


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def store_block_event(i, t, best, kind, partner, cb, ck, cp, strip, d, etime, cand):
    """Disk i's event from its exits (best, kind, partner) and the block's result (cb, ck,
    cp); with the strip scheme the collision is also kept in cand[i], and wins only if
    strictly earlier than the exits."""
    if strip:
        cand[i].time = t + cb
        cand[i].partner = cp
        cand[i].pcount = d[cp].count
        if cb < best:
            best, kind, partner = cb, COLLISION, cp
    else:
        best, kind, partner = cb, ck, cp
    store_event(i, t, best, kind, partner, d, etime)


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def store_event(i, t, dt, kind, partner, d, etime):
    """Disk i's next event: `kind` with `partner` (disk or side) after dt."""
    etime[i] = t + dt
    d[i].kind = kind
    d[i].partner = partner
    d[i].pcount = d[partner].count if kind == COLLISION else 0


@njit(cache=True, error_model="numpy", _nrt=False)
def predict_crossed(i, t, d, etime, cells, geo, cand, side):
    """Strip scheme: disk i has just crossed into a cell across `side` (at time t, on its
    unchanged course). Of the block around its new cell only the three cells across that
    side are new; every other cell was searched since i's last full prediction, so cand[i]
    (the earliest collision found since) stands for them. A partner that changed course
    since makes cand[i] stale, which is detected when it is popped, as any stale event (its
    time still bounds i's other collisions: it was the earliest of them). A disk that moved
    into one of those cells since searched i's cell itself: a cell it enters is next to it.
    So only the strip is searched, and the event is the earlier of the strip's, cand[i]'s
    and the new cell's exits."""
    width, height = geo.width, geo.height
    ncx, ncy, periodic = geo.ncx, geo.ncy, geo.periodic
    x = d[i].x
    y = d[i].y
    vx = d[i].vx
    vy = d[i].vy
    cx = np.int64(d[i].cx)
    cy = np.int64(d[i].cy)
    best, kind, partner = cell_exit(i, d, geo)

    kx0, kx1, ky0, ky1 = cx - 1, cx + 1, cy - 1, cy + 1
    if side == RIGHT:
        kx0 = kx1
    elif side == LEFT:
        kx1 = kx0
    elif side == TOP:
        ky0 = ky1
    else:
        ky1 = ky0
    cb = np.inf
    cp = 0
    for ky in range(ky0, ky1 + 1):
        kyw, image_y, inside = neighbour_cell(ky, ncy, periodic)
        if not inside:
            continue
        shift_y = image_y * height
        for kx in range(kx0, kx1 + 1):
            kxw, image_x, inside = neighbour_cell(kx, ncx, periodic)
            if not inside:
                continue
            shift_x = image_x * width
            row = kyw * ncx + kxw
            for s in range(1, cells[row, 0] + 1):
                j = cells[row, s]
                lag = t - d[j].t
                dx = x - (fma(d[j].vx, lag, d[j].x) + shift_x)
                dy = y - (fma(d[j].vy, lag, d[j].y) + shift_y)
                dtc = pair_time(dx, dy, vx - d[j].vx, vy - d[j].vy)
                if dtc < cb:
                    cb, cp = dtc, j
    if t + cb < cand[i].time:
        cand[i].time = t + cb
        cand[i].partner = cp
        cand[i].pcount = d[cp].count
    if cand[i].time < t + best:
        etime[i] = cand[i].time
        d[i].kind = COLLISION
        d[i].partner = cand[i].partner
        d[i].pcount = cand[i].pcount
    else:
        etime[i] = t + best
        d[i].kind = kind
        d[i].partner = partner
        d[i].pcount = 0


# --------------------------------------------------------------------- event queue
# Disk i's event time is etime[i]. Both designs keep (event time, disk) rows in one NODE
# array `q`, ordered by time with ties to the lower disk, so the earliest event is always
# row 1 and both designs pop the same sequence.
#
# The tournament tree's leaves are groups of GROUP consecutive disks, whose etime entries
# fill one cache line: a leaf holds its group's earliest (time, disk), found by a
# branch-free scan of the line. Against one leaf per disk this takes three levels off
# every update's path (each a cache miss at large N) and makes the tree 8 times smaller.
GROUP = 8
GROUP_SHIFT = 3


def event_time_rows(n):
    """Length of etime: n rounded up to whole groups (the padding stays at inf)."""
    return -(-n // GROUP) * GROUP


def queue_rows(n, queue):
    """Rows of `q`: a tournament tree over leaf_base >= n / GROUP leaves (TREE), or a heap
    in rows 1..n (HEAP)."""
    return 2 * leaf_base_for(n) if queue == TREE else n + 1


def leaf_base_for(n):
    groups = -(-n // GROUP)
    return 1 << max(1, (groups - 1).bit_length())


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def earlier(ta, ia, tb, ib):
    return (ta < tb) | ((ta == tb) & (ia < ib))


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def group_winner(etime, g):
    """Earliest (time, disk) of group g; ties go to the lower disk (strict <)."""
    base = g << GROUP_SHIFT
    t = etime[base]
    w = base
    for k in range(1, GROUP):
        tk = etime[base + k]
        better = tk < t
        t = tk if better else t
        w = base + k if better else w
    return t, w


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def tree_match(q, node, t, w):
    """Play the match of `node` (holding (t, w)) against its sibling and store the winner in
    the parent: reads only the sibling row (no indirection) and compiles to selects."""
    st = q[node ^ 1].time
    sw = q[node ^ 1].disk
    sibling_wins = earlier(st, sw, t, w)
    t = st if sibling_wins else t
    w = sw if sibling_wins else w
    node >>= 1
    q[node].time = t
    q[node].disk = w
    return node, t, w


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def tree_update(q, leaf_base, etime, i):
    """Disk i's event time changed: replay its group's leaf, then the matches from that
    leaf to the root."""
    g = i >> GROUP_SHIFT
    t, w = group_winner(etime, g)
    node = leaf_base + g
    q[node].time = t
    q[node].disk = w
    while node > 1:
        node, t, w = tree_match(q, node, t, w)


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def tree_update_pair(q, leaf_base, etime, i, j):
    """Both colliding disks' new events: replay the two paths up to where they meet, then
    the common path once. Leaves the tree exactly as two tree_update calls would (every
    node holds the earliest (time, disk) of its subtree), with fewer matches."""
    gi = i >> GROUP_SHIFT
    gj = j >> GROUP_SHIFT
    if gi == gj:
        tree_update(q, leaf_base, etime, i)
        return
    ti, wa = group_winner(etime, gi)
    tj, wb = group_winner(etime, gj)
    a = leaf_base + gi
    b = leaf_base + gj
    q[a].time = ti
    q[a].disk = wa
    q[b].time = tj
    q[b].disk = wb
    while (a >> 1) != (b >> 1):  # both leaves are at the same depth
        a, ti, wa = tree_match(q, a, ti, wa)
        b, tj, wb = tree_match(q, b, tj, wb)
    # a and b are now siblings: their match, then the common path to the root.
    node, t, w = tree_match(q, a, ti, wa)
    while node > 1:
        node, t, w = tree_match(q, node, t, w)


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def heap_place(q, qslot, s, t, w):
    q[s].time = t
    q[s].disk = w
    qslot[w] = s


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def heap_update(q, qslot, i, t):
    """Binary heap in rows 1..n (children of row s: 2s and 2s + 1); disk i sits in row
    qslot[i]. Move its entry up if its time fell, else down."""
    n = qslot.shape[0]
    s = qslot[i]
    w = i
    if earlier(t, w, q[s].time, w):
        while s > 1 and earlier(t, w, q[s >> 1].time, q[s >> 1].disk):
            heap_place(q, qslot, s, q[s >> 1].time, q[s >> 1].disk)
            s >>= 1
    else:
        while 2 * s <= n:
            c = 2 * s
            if c < n and earlier(q[c + 1].time, q[c + 1].disk, q[c].time, q[c].disk):
                c += 1
            if not earlier(q[c].time, q[c].disk, t, w):
                break
            heap_place(q, qslot, s, q[c].time, q[c].disk)
            s = c
    heap_place(q, qslot, s, t, w)


# Not inlined, nor are the prefetch waves below: each has several call sites, and
# inlining them all took the kernels' compilation from 10.4 to 14.1 s for no measurable
# speed (N = 256 and 10^6).
@njit(cache=True, error_model="numpy", _nrt=False)
def queue_update(q, qslot, leaf_base, queue, etime, i):
    """Disk i's next event is now at time etime[i]."""
    if queue == TREE:
        tree_update(q, leaf_base, etime, i)
    else:
        heap_update(q, qslot, i, etime[i])


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def queue_update_pair(q, qslot, leaf_base, queue, etime, i, j):
    """Both colliding disks' next events changed."""
    if queue == TREE:
        tree_update_pair(q, leaf_base, etime, i, j)
    else:
        heap_update(q, qslot, i, etime[i])
        heap_update(q, qslot, j, etime[j])


@njit(cache=True, error_model="numpy", _nrt=False)
def queue_build(q, qslot, leaf_base, queue, etime, n):
    etime[n:] = np.inf  # padding of the last group never wins
    if queue == TREE:
        groups = etime.shape[0] >> GROUP_SHIFT
        for g in range(leaf_base):
            t, w = group_winner(etime, g) if g < groups else (np.inf, g << GROUP_SHIFT)
            q[leaf_base + g].time = t
            q[leaf_base + g].disk = w
        for node in range(leaf_base - 1, 0, -1):
            a = 2 * node
            c = a + 1 if earlier(q[a + 1].time, q[a + 1].disk, q[a].time, q[a].disk) else a
            q[node].time = q[c].time
            q[node].disk = q[c].disk
    else:
        q[0].time = -np.inf  # unused
        for k in range(n):
            heap_place(q, qslot, k + 1, etime[k], k)
        for s in range(n // 2, 0, -1):  # Floyd's heapify: sift each parent down
            heap_update(q, qslot, q[s].disk, q[s].time)


# --------------------------------------------------------------------- cell grid
@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def cell_insert(i, cx, cy, ncx, d, cells):
    """Append disk i to cell (cx, cy). False if the cell is full (see cell_capacity)."""
    c = cy * ncx + cx
    k = cells[c, 0] + 1
    if k >= cells.shape[1]:
        return False
    cells[c, 0] = k
    cells[c, k] = i
    d[i].slot = k
    d[i].cx = cx
    d[i].cy = cy
    return True


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def cell_remove(i, ncx, d, cells):
    """Take disk i out of its cell: the cell's last member moves into i's slot."""
    c = np.int64(d[i].cy) * ncx + d[i].cx
    k = cells[c, 0]
    last = cells[c, k]
    cells[c, d[i].slot] = last
    d[last].slot = d[i].slot
    cells[c, 0] = k - 1


@njit(cache=True, error_model="numpy", _nrt=False)
def grid_build(state, space):
    """Sort the disks into cells; -1 if all fit, else the first disk that did not."""
    d, cells = state.disks, space.cells
    geo = geometry_of(space)
    cells[:, :] = 0
    for i in range(d.shape[0]):
        cx = min(max(int(math.floor(d[i].x / geo.cw)), 0), geo.ncx - 1)
        cy = min(max(int(math.floor(d[i].y / geo.ch)), 0), geo.ncy - 1)
        if not cell_insert(i, cx, cy, geo.ncx, d, cells):
            return i
    return -1



# --------------------------------------------------------------------- neighbour lists
# The list scheme (as in the classic Verlet-list EDMD): each disk i has a shell centre c_i
# (its position when its list was built) and a list of the disks j with |c_i - c_j| <
# 2a + 2 shell; while both stay within `shell` of their centres only listed pairs can touch.
# A disk's events: a collision with a listed disk, a wall, or leaving its shell (SHELL), at
# which its list is rebuilt around its new centre. Lists are symmetric (j in i's list iff i
# in j's), so a disk that changes course re-predicts against every disk it can meet.
# The cell grid holds the disks by their centres, cells at least 2a + 2 shell wide; a disk
# changes cell only when its list is rebuilt (no cell crossings). Row i of `lists` (uint32)
# is [count, entry, ...]; an entry is j | code << LIST_SHIFT_BITS, code = (sx + 1) | (sy + 1)
# << 2, the periodic image (sx, sy) in box lengths of j beside i (0, 0 with walls).
LIST_SHIFT_BITS = 28
LIST_INDEX_MASK = (1 << LIST_SHIFT_BITS) - 1
LIST_MARGIN = 1e-9  # on the list radius: a shell exit found a hair late by round-off


def list_capacity(shell):
    """Most neighbours a list holds: the listed disks lie within 2a + 3 shell + a of c_i,
    each with area pi a^2 of that circle's, which also holds disk i."""
    return int((3.0 + 3.0 * shell + 1e-6) ** 2)


def centre_cell_capacity(cw, ch, shell):
    """Most shell centres a cw x ch cell can hold: centres are at least 2a - 2 shell apart
    (the squares bound of cell_capacity, squares of side (2a - 2 shell) / sqrt(2))."""
    gap = 2.0 - 2.0 * shell
    square = gap / math.sqrt(2.0) * (1.0 - 1e-6)
    squares = (int(cw / square) + 1) * (int(ch / square) + 1)
    area = int((cw + gap) * (ch + gap) / (math.pi * 0.25 * gap * gap) + 1.0)
    return min(squares, area)


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def wall_time(p, v, size, low_side, high_side):
    """(time, kind, side) of the next wall hit along one axis of a walled box."""
    up = v > 0.0
    dt = max(((size - RADIUS if up else RADIUS) - p) / v, 0.0)
    moving = v != 0.0
    return ((dt if moving else np.inf), (WALL if moving else NO_EVENT),
            ((high_side if up else low_side) if moving else -1))


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def list_entry(j, sx, sy):
    return np.uint32(j | (((sx + 1) | ((sy + 1) << 2)) << LIST_SHIFT_BITS))


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def listed_exits(i, d, geo, centre):
    """(time, kind, side) of disk i's first wall hit (walled box) or exit from its shell."""
    x = d[i].x
    y = d[i].y
    vx = d[i].vx
    vy = d[i].vy
    best, kind, side = np.inf, NO_EVENT, -1
    if geo.periodic == 0:
        best, kind, side = wall_time(x, vx, geo.width, LEFT, RIGHT)
        dt, k, s = wall_time(y, vy, geo.height, BOTTOM, TOP)
        if dt < best:
            best, kind, side = dt, k, s
    # Leaving the shell: |r - c + v tau| = shell, the positive root (stable form); a disk a
    # hair outside by round-off leaves at once.
    ex = x - centre[i, 0]
    ey = y - centre[i, 1]
    a = vx * vx + vy * vy
    b = ex * vx + ey * vy
    c = ex * ex + ey * ey - geo.shell * geo.shell
    root = math.sqrt(max(b * b - a * c, 0.0))
    outward = b > 0.0  # a coin flip: the root's form chosen by selects, not a branch
    tau = (-c if outward else root - b) / (b + root if outward else a)
    tau = 0.0 if c >= 0.0 else tau
    if a > 0.0 and tau < best:
        best, kind, side = tau, SHELL, -1
    return best, kind, side


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def listed_time(e, t, x, y, vx, vy, d, width, height):
    """(time, disk): when the disk at (x, y) moving at (vx, vy) at time t meets the disk of
    list entry e (in the periodic image the entry names)."""
    j = e & LIST_INDEX_MASK
    code = e >> LIST_SHIFT_BITS
    shift_x = np.float64(np.int64(code & 3) - 1) * width
    shift_y = np.float64(np.int64(code >> 2) - 1) * height
    lag = t - d[j].t
    dx = x - (fma(d[j].vx, lag, d[j].x) + shift_x)
    dy = y - (fma(d[j].vy, lag, d[j].y) + shift_y)
    return pair_time(dx, dy, vx - d[j].vx, vy - d[j].vy), j


# Called from the event loop itself (predict_any): called through predict, as a second call
# with all of predict's arguments, a list prediction took twice as long; inlined into the
# loop's four call sites it was no faster and slowed the cell schemes by 3-5%.
@njit(cache=True, error_model="numpy", _nrt=False)
def predict_listed(i, t, d, etime, geo, lists, centre):
    """predict with neighbour lists: walls, the shell exit, the listed disks."""
    x, y, vx, vy = d[i].x, d[i].y, d[i].vx, d[i].vy
    best, kind, partner = listed_exits(i, d, geo, centre)
    for k in range(1, lists[i, 0] + 1):
        dt, j = listed_time(lists[i, k], t, x, y, vx, vy, d, geo.width, geo.height)
        if dt < best:
            best, kind, partner = dt, COLLISION, j
    store_event(i, t, best, kind, partner, d, etime)


@njit(cache=True, error_model="numpy", _nrt=False)
def predict_listed_pair(i, j, t, d, etime, geo, lists, centre):
    """predict_listed for both disks of a collision, their lists walked side by side: two
    independent chains of roots keep the pipelines fuller than one after the other (the
    same events, bit for bit)."""
    width, height = geo.width, geo.height
    xi, yi, vxi, vyi = d[i].x, d[i].y, d[i].vx, d[i].vy
    xj, yj, vxj, vyj = d[j].x, d[j].y, d[j].vx, d[j].vy
    bi, ki, pi = listed_exits(i, d, geo, centre)
    bj, kj, pj = listed_exits(j, d, geo, centre)
    mi = lists[i, 0]
    mj = lists[j, 0]
    both = min(mi, mj)
    for k in range(1, both + 1):
        dt, p = listed_time(lists[i, k], t, xi, yi, vxi, vyi, d, width, height)
        if dt < bi:
            bi, ki, pi = dt, COLLISION, p
        dt, p = listed_time(lists[j, k], t, xj, yj, vxj, vyj, d, width, height)
        if dt < bj:
            bj, kj, pj = dt, COLLISION, p
    for k in range(both + 1, mi + 1):
        dt, p = listed_time(lists[i, k], t, xi, yi, vxi, vyi, d, width, height)
        if dt < bi:
            bi, ki, pi = dt, COLLISION, p
    for k in range(both + 1, mj + 1):
        dt, p = listed_time(lists[j, k], t, xj, yj, vxj, vyj, d, width, height)
        if dt < bj:
            bj, kj, pj = dt, COLLISION, p
    store_event(i, t, bi, ki, pi, d, etime)
    store_event(j, t, bj, kj, pj, d, etime)


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def predict_any(i, t, d, etime, cells, near, geo, cand, lists, centre):
    """Disk i's next event, by the state's neighbour search."""
    if lists.shape[0] > 0:
        predict_listed(i, t, d, etime, geo, lists, centre)
    else:
        predict(i, t, d, etime, cells, near, geo, cand)


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def list_remove(lists, j, i):
    """Take i out of j's list (the last entry moves into its place)."""
    m = lists[j, 0]
    for k in range(1, m + 1):
        if (lists[j, k] & LIST_INDEX_MASK) == i:
            lists[j, k] = lists[j, m]
            lists[j, 0] = m - 1
            return


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def list_gather(i, d, cells, lists, centre, geo, only_above):
    """Add to i's list, and i to theirs, the disks whose centres are within the list
    radius of c_i (only those above i if `only_above`: the first build, pair by pair).
    DONE, or LIST_FULL."""
    ncx, ncy = geo.ncx, geo.ncy
    cx = np.int64(d[i].cx)
    cy = np.int64(d[i].cy)
    reach = 2.0 * (1.0 + LIST_MARGIN) + 2.0 * geo.shell
    reach2 = reach * reach
    cap = lists.shape[1] - 1
    for ddy in range(-1, 2):
        ky, sy, inside = neighbour_cell(cy + ddy, ncy, geo.periodic)
        if not inside:
            continue
        for ddx in range(-1, 2):
            kx, sx, inside = neighbour_cell(cx + ddx, ncx, geo.periodic)
            if not inside:
                continue
            row = ky * ncx + kx
            for s in range(1, cells[row, 0] + 1):
                j = cells[row, s]
                if j == i or (only_above and j < i):
                    continue
                gx = centre[i, 0] - (centre[j, 0] + sx * geo.width)
                gy = centre[i, 1] - (centre[j, 1] + sy * geo.height)
                if gx * gx + gy * gy < reach2:
                    mi = lists[i, 0] + 1
                    mj = lists[j, 0] + 1
                    if mi > cap or mj > cap:
                        return LIST_FULL
                    lists[i, mi] = list_entry(j, sx, sy)
                    lists[i, 0] = mi
                    lists[j, mj] = list_entry(i, -sx, -sy)
                    lists[j, 0] = mj
    return DONE


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def centre_cell(x, y, geo):
    cx = min(max(int(math.floor(x / geo.cw)), 0), geo.ncx - 1)
    cy = min(max(int(math.floor(y / geo.ch)), 0), geo.ncy - 1)
    return cx, cy


@njit(cache=True, error_model="numpy", _nrt=False)
def rebuild_list(i, d, image, cells, lists, centre, geo):
    """Disk i left its shell (it is at the current time): wrap it into the box (periodic),
    take it out of its neighbours' lists, centre its shell on its position, move it to that
    centre's cell and gather its new list. DONE, CELL_FULL or LIST_FULL."""
    if geo.periodic != 0:
        if d[i].x >= geo.width:
            d[i].x -= geo.width
            image[i, 0] += 1
        elif d[i].x < 0.0:
            d[i].x += geo.width
            image[i, 0] -= 1
        if d[i].y >= geo.height:
            d[i].y -= geo.height
            image[i, 1] += 1
        elif d[i].y < 0.0:
            d[i].y += geo.height
            image[i, 1] -= 1
    for k in range(1, lists[i, 0] + 1):
        list_remove(lists, lists[i, k] & LIST_INDEX_MASK, i)
    lists[i, 0] = 0
    centre[i, 0] = d[i].x
    centre[i, 1] = d[i].y
    cx, cy = centre_cell(d[i].x, d[i].y, geo)
    if cx != d[i].cx or cy != d[i].cy:
        cell_remove(i, geo.ncx, d, cells)
        if not cell_insert(i, cx, cy, geo.ncx, d, cells):
            return CELL_FULL
    return list_gather(i, d, cells, lists, centre, geo, False)


@njit(cache=True, error_model="numpy", _nrt=False)
def lists_build(state, space):
    """Every disk's list around its present position (after grid_build): DONE or
    LIST_FULL."""
    d, lists, centre = state.disks, state.lists, state.centre
    geo = geometry_of(space)
    for i in range(d.shape[0]):
        centre[i, 0] = d[i].x
        centre[i, 1] = d[i].y
        lists[i, 0] = 0
    for i in range(d.shape[0]):
        status = list_gather(i, d, space.cells, lists, centre, geo, True)
        if status != DONE:
            return status
    return DONE


# --------------------------------------------------------------------- renormalisation
@njit(cache=True, error_model="numpy", _nrt=False)
def renormalise(state, space, clock, target_energy):
    """Bring every disk to now, restart the clock at 0 and rescale velocities.

    The scale factor is a power of two, so rescaling is exact and the event sequence is
    unchanged (hard-disk dynamics does not depend on the speed scale). The running energy
    is re-summed from the velocities so round-off cannot accumulate across segments.
    Rough disks: E includes the rotational energy, and a*w (`spin`) scales like v.
    """
    d, tlast, spin = state.disks, state.last_collision, state.spin
    t = clock[C_TIME]
    for i in range(d.shape[0]):
        advance(d, i, t)
        d[i].t = 0.0
    rotation = rotational_energy(spin, rule_of(space).moment_of_inertia)
    energy = translational_energy(state) + rotation  # + 0.0 without rotation: bit for bit
    scale = 1.0
    if energy > 0.0:
        scale = 2.0 ** round(0.5 * math.log2(target_energy / energy))
    for i in range(d.shape[0]):
        d[i].vx *= scale
        d[i].vy *= scale
    for i in range(spin.shape[0]):
        spin[i] *= scale
    clock[C_ENERGY_ROT] = rotation * scale * scale
    clock[C_ENERGY_ROT_COMP] = 0.0
    clock[C_ROT_RESUM_BELOW] = clock[C_ENERGY_ROT] * RESUM_FACTOR
    for i in range(d.shape[0]):
        tlast[i] = (tlast[i] - t) / scale  # -inf (never collided) stays -inf
    clock[C_ELAPSED] = (clock[C_ELAPSED] + t) / scale
    clock[C_VIRIAL] *= scale
    for k in range(4):
        clock[C_WALL_IMPULSE + k] *= scale
    clock[C_TIME] = 0.0
    clock[C_STALL_FROM] = (clock[C_STALL_FROM] - t) / scale
    clock[C_STALL_SPAN] /= scale
    clock[C_ENERGY] = energy * scale * scale
    clock[C_ENERGY_COMP] = 0.0
    clock[C_RESUM_BELOW] = clock[C_ENERGY] * RESUM_FACTOR
    clock[C_LOG_UNIT] -= math.log(scale)


@njit(cache=True, error_model="numpy", _nrt=False)
def predict_all(state, space, queue, t):
    """Predict every disk's event (all at time t) and build the queue."""
    d, etime = state.disks, state.event_times
    geo = geometry_of(space)
    for i in range(d.shape[0]):
        predict_any(i, t, d, etime, space.cells, space.near, geo, state.candidate,
                    state.lists, state.centre)
    queue_build(queue.tree, queue.qslot, queue.leaf_base, space.grid[G_QUEUE], etime,
                d.shape[0])


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def translational_energy(state):
    d = state.disks
    energy = 0.0
    for k in range(d.shape[0]):
        energy += 0.5 * (d[k].vx * d[k].vx + d[k].vy * d[k].vy)
    return energy


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def rotational_energy(spin, kappa):
    """sum I w^2 / 2 = kappa / 2 sum (a w)^2 (m = 1); 0 without rotation."""
    energy = 0.0
    for k in range(spin.shape[0]):
        energy += 0.5 * kappa * spin[k] * spin[k]
    return energy


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def resum_rotation(spin, kappa, clock):
    """Re-sum the running rotational energy from the spins (as E is, once per e-fold)."""
    energy = rotational_energy(spin, kappa)
    clock[C_ENERGY_ROT] = energy
    clock[C_ENERGY_ROT_COMP] = 0.0
    clock[C_ROT_RESUM_BELOW] = energy * RESUM_FACTOR
    return energy


# --------------------------------------------------------------------- observers
@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def observe(step, t, state, space, clock, record):
    """Record what was asked for at this step. obs = [log stride, snapshot every, start,
    trace every, start]; 0 disables. Recording never changes the state (positions are
    extrapolated into the output), so observers cannot perturb a trajectory."""
    d, image = state.disks, state.image
    obs = record.obs
    stride = obs[0]
    if stride == 1:  # the usual case, without an integer division per step
        record.log_e[step] = math.log(clock[C_ENERGY]) + 2.0 * clock[C_LOG_UNIT]
    elif stride > 0 and step % stride == 0:
        record.log_e[step // stride] = math.log(clock[C_ENERGY]) + 2.0 * clock[C_LOG_UNIT]
    if record.log_e_rot.shape[0] > 0 and step % stride == 0:  # rough disks
        record.log_e_rot[step // stride] = (math.log(clock[C_ENERGY_ROT])
                                            + 2.0 * clock[C_LOG_UNIT])
    every = obs[1]
    if every > 0 and step >= obs[2] and (step - obs[2]) % every == 0:
        k = (step - obs[2]) // every
        if k < record.snap_pos.shape[0]:
            geo = geometry_of(space)
            width, height = geo.width, geo.height
            for i in range(d.shape[0]):
                lag = t - d[i].t
                record.snap_pos[k, i, 0] = d[i].x + d[i].vx * lag + image[i, 0] * width
                record.snap_pos[k, i, 1] = d[i].y + d[i].vy * lag + image[i, 1] * height
                record.snap_vel[k, i, 0] = d[i].vx
                record.snap_vel[k, i, 1] = d[i].vy
            for i in range(record.snap_spin.shape[1]):
                record.snap_spin[k, i] = state.spin[i]
            record.snap_unit[k] = clock[C_LOG_UNIT]
            record.snap_log_e[k] = math.log(clock[C_ENERGY]) + 2.0 * clock[C_LOG_UNIT]
    every = obs[3]
    if every > 0 and step >= obs[4] and (step - obs[4]) % every == 0:
        k = (step - obs[4]) // every
        if k < record.trace_vel.shape[0]:
            for m in range(record.trace_disks.shape[0]):
                record.trace_vel[k, m, 0] = d[record.trace_disks[m]].vx
                record.trace_vel[k, m, 1] = d[record.trace_disks[m]].vy
            record.trace_unit[k] = clock[C_LOG_UNIT]


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def record_pair(pairs, k, i, j):
    """The k-th disk-disk collision was between i and j (if pairs are recorded)."""
    if k < pairs.shape[0]:
        pairs[k, 0] = min(i, j)
        pairs[k, 1] = max(i, j)


# --------------------------------------------------------------------- the rules
@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def minimum_image(dx, size):
    if dx > 0.5 * size:
        return dx - size
    if dx < -0.5 * size:
        return dx + size
    return dx


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def kahan_add(clock, total_slot, comp_slot, value):
    """clock[total_slot] += value, Kahan-compensated (clock[comp_slot]): a running sum over
    millions of collisions would otherwise drift within a segment. Returns the new sum."""
    y = value - clock[comp_slot]
    total = clock[total_slot] + y
    clock[comp_slot] = (total - clock[total_slot]) - y
    clock[total_slot] = total
    return total


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def collide_disks(state, i, j, t, geo, rule, clock):
    """Disks i and j touch at time t (both brought to t): apply the collision rule (rough
    disks: the rough rule with restitution r, roughness beta, inertia kappa), with the TC
    model, and book the energy lost and the virial."""
    d, tlast = state.disks, state.last_collision
    dx = d[j].x - d[i].x
    dy = d[j].y - d[i].y
    if geo.periodic == 1:
        dx = minimum_image(dx, geo.width)
        dy = minimum_image(dy, geo.height)
    dist = math.sqrt(dx * dx + dy * dy)
    r_now = rule.normal_restitution
    if rule.tc_duration > 0.0 and r_now < 1.0:
        # TC model (Luding & McNamara 1998): a disk that collided less than tc ago
        # collides elastically in the normal direction, which stops inelastic collapse.
        # tc is in units of a / v_rms of the current state.
        tc_now = rule.tc_duration * math.sqrt(d.shape[0] / (2.0 * clock[C_ENERGY]))
        if t - tlast[i] < tc_now or t - tlast[j] < tc_now:
            r_now = 1.0
        tlast[i] = t
        tlast[j] = t
    if state.spin.shape[0] > 0:  # rough disks; the running rotational energy as E's
        kappa = rule.moment_of_inertia
        loss, gn, rot_gain = collide_rough(d, state.spin, i, j, dx / dist, dy / dist,
                                           r_now, rule.roughness, kappa)
        rotation = kahan_add(clock, C_ENERGY_ROT, C_ENERGY_ROT_COMP, rot_gain)
        if rotation < clock[C_ROT_RESUM_BELOW]:
            resum_rotation(state.spin, kappa, clock)
    else:
        loss, gn = collide(d, i, j, dx / dist, dy / dist, rule.tangential_restitution, r_now)
    d[i].count += 1
    d[j].count += 1
    kahan_add(clock, C_ENERGY, C_ENERGY_COMP, -loss)
    clock[C_VIRIAL] += 2.0 * 0.5 * (1.0 + r_now) * abs(gn)


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def reflect(d, i, side, clock):
    """Disk i hits the wall on `side`: mirror its velocity, book the impulse on that wall."""
    if side <= RIGHT:
        clock[C_WALL_IMPULSE + side] += 2.0 * abs(d[i].vx)
        d[i].vx = -d[i].vx
    else:
        clock[C_WALL_IMPULSE + side] += 2.0 * abs(d[i].vy)
        d[i].vy = -d[i].vy
    d[i].count += 1


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def cross_cell(d, i, side, image, cells, geo):
    """Move disk i into the next cell across `side`. Leaving a periodic box it re-enters on
    the far side, shifted by a box length (its image counter keeps the unwrapped position).
    False if that cell is full (the disks overlap)."""
    cx = np.int64(d[i].cx)
    cy = np.int64(d[i].cy)
    if side == RIGHT:
        cx += 1
        if cx == geo.ncx:
            cx = 0
            d[i].x -= geo.width
            image[i, 0] += 1
    elif side == LEFT:
        cx -= 1
        if cx < 0:
            cx = geo.ncx - 1
            d[i].x += geo.width
            image[i, 0] -= 1
    elif side == TOP:
        cy += 1
        if cy == geo.ncy:
            cy = 0
            d[i].y -= geo.height
            image[i, 1] += 1
    else:
        cy -= 1
        if cy < 0:
            cy = geo.ncy - 1
            d[i].y += geo.height
            image[i, 1] -= 1
    cell_remove(i, geo.ncx, d, cells)
    return cell_insert(i, cx, cy, geo.ncx, d, cells)


# --------------------------------------------------------------------- stop detectors
# Stall: more than stall_limit events within STALL_SPAN (in units of a/v_rms) means time
# has stopped (a jammed packing or inelastic collapse). Idle: a leaky bucket of events that
# are not steps; it trips when a run averages more than IDLE_LEAK such events per step for
# long (a lone disk, or streams that never meet). Their state survives between kernel
# calls in the clock, so progress stops cannot hide a stall.
Detectors = namedtuple("Detectors", ["stall_from", "stall_span", "stall_events", "idle_events"])


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def stall_limit(n):
    return 1000 + 10 * n


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def idle_limit(n):
    return 1000000 + 1000 * n


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def stall_span_now(n, energy):
    """STALL_SPAN in the current time unit. a/v_rms changes slowly: refreshed when E is
    re-summed (each e-fold), not per event."""
    return STALL_SPAN * math.sqrt(n / (2.0 * energy))


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def load_detectors(clock):
    return Detectors(clock[C_STALL_FROM], clock[C_STALL_SPAN], int(clock[C_STALL_EVENTS]),
                     int(clock[C_IDLE_EVENTS]))


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def watch_stall(det, t_event, span_now):
    """One more event at t_event: counted if within the span of the current run of events,
    else a new run starts there."""
    if t_event - det.stall_from <= det.stall_span:
        return Detectors(det.stall_from, det.stall_span, det.stall_events + 1, det.idle_events)
    return Detectors(t_event, span_now, 0, det.idle_events)


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def watch_idle(det, stepped):
    idle = max(0, det.idle_events - IDLE_LEAK) if stepped else det.idle_events + 1
    return Detectors(det.stall_from, det.stall_span, det.stall_events, idle)


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def stop(status, t, det, clock):
    """The one way out of run_segment: keep the time and the detectors' state."""
    clock[C_TIME] = t
    clock[C_STALL_FROM] = det.stall_from
    clock[C_STALL_SPAN] = det.stall_span
    clock[C_STALL_EVENTS] = det.stall_events
    clock[C_IDLE_EVENTS] = det.idle_events
    return status


# --------------------------------------------------------------------- large-N pipeline
# From PREFETCH_FROM_N disks on, the state lives in DRAM and each event's loads are cache
# misses. The helpers below only start loads (results never depend on them); they are
# called at fixed points of the event loop.
@njit(cache=True, error_model="numpy", _nrt=False)
def likely_next_two(q, leaf_base, i):
    """The disks of the two events after disk i's (the root), most likely: the best and
    second-best siblings of i's path from level RUNNER_SKIP up, the latter also against the
    siblings of the best one's own path inside its subtree."""
    node = leaf_base + (i >> GROUP_SHIFT)
    t1 = np.inf
    w1 = 0
    s1 = 1
    t2 = np.inf
    w2 = 0
    h = RUNNER_SKIP
    while (node >> h) > 1:
        s = (node >> h) ^ 1
        st = q[s].time
        sw = q[s].disk
        first = earlier(st, sw, t1, w1)
        second = earlier(st, sw, t2, w2)
        t2 = t1 if first else (st if second else t2)
        w2 = w1 if first else (sw if second else w2)
        t1 = st if first else t1
        w1 = sw if first else w1
        s1 = s if first else s1
        h += 1
    node = leaf_base + (w1 >> GROUP_SHIFT)
    h = RUNNER_SKIP
    while (node >> h) > s1:  # the path from w1's leaf up to (not including) s1
        s = (node >> h) ^ 1
        st = q[s].time
        sw = q[s].disk
        second = earlier(st, sw, t2, w2)
        t2 = st if second else t2
        w2 = sw if second else w2
        h += 1
    return w1, w2


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def prefetch_queue_path(q, leaf_base, w):
    """The lower PREFETCH_LEVELS nodes of disk w's path in the tree (the upper ones stay
    cached)."""
    node = leaf_base + (w >> GROUP_SHIFT)
    for _ in range(PREFETCH_LEVELS):
        prefetch(q, node)
        node >>= 1


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def searched_cell(d, w, strip):
    """The cell around which disk w's next event searches; with the strip scheme, after a
    cell crossing the one it crosses into (unwrapped: the prefetches clamp at the box's
    edges)."""
    cx = np.int64(d[w].cx)
    cy = np.int64(d[w].cy)
    if strip and d[w].kind == CELL:
        side = d[w].partner
        cx += 1 if side == RIGHT else (-1 if side == LEFT else 0)
        cy += 1 if side == TOP else (-1 if side == BOTTOM else 0)
    return cx, cy


@njit(cache=True, error_model="numpy", _nrt=False)
def prefetch_neighbours(d, cells, cx, cy, ncx, ncy):
    """The records of the disks in the 3x3 block of cells around (cx, cy)."""
    for ky in range(max(cy - 1, 0), min(cy + 2, ncy)):
        for kx in range(max(cx - 1, 0), min(cx + 2, ncx)):
            row = ky * ncx + kx
            for s in range(1, cells[row, 0] + 1):
                prefetch(d, cells[row, s])


@njit(cache=True, error_model="numpy", _nrt=False)
def prefetch_second_wave(d, q, cells, cand, w, leaf_base, ncx, ncy):
    """The misses disk w's event will take once its record is known (prefetched an event
    earlier): its cells, its partner, its queue path (and its strip candidate)."""
    strip = cand.shape[0] > 0
    cx, cy = searched_cell(d, w, strip)
    prefetch_block(cells, cx, cy, ncx, ncy)
    if strip:
        prefetch(cand, w)
    if d[w].kind == COLLISION:
        prefetch(d, d[w].partner)
    prefetch_queue_path(q, leaf_base, w)


@njit(cache=True, error_model="numpy", _nrt=False)
def prefetch_third_wave(d, cells, w, strip, ncx, ncy):
    """Disk w's neighbours and its partner's cells (after the second wave has arrived).
    With the first two waves: N = 10^6 0.63 -> 0.91 M collisions per CPU second."""
    cx, cy = searched_cell(d, w, strip)
    prefetch_neighbours(d, cells, cx, cy, ncx, ncy)
    if d[w].kind == COLLISION:
        j = d[w].partner
        prefetch_block(cells, d[j].cx, d[j].cy, ncx, ncy)


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def prefetch_popped(d, etime, q, cells, cand, leaf_base, i, ahead, ncx, ncy):
    """At the top of disk i's event: start all its misses at once (its record and event
    time, its cells, its own and its partner's queue paths; N = 10^6 +7%), and, with the
    tree (`ahead`), the pipeline of the likely next two events: the record of the one after
    next (its second wave then starts at the next event's top: +10-15%), the second wave of
    the next one. Returns the next one's disk (its third wave follows the first
    prediction)."""
    prefetch(d, i)
    prefetch(etime, i)
    prefetch_queue_path(q, leaf_base, i)
    w = 0
    if ahead:
        w, w2 = likely_next_two(q, leaf_base, i)
        prefetch(d, w2)
        prefetch_second_wave(d, q, cells, cand, w, leaf_base, ncx, ncy)  # w's record is here
    strip = cand.shape[0] > 0
    cx, cy = searched_cell(d, i, strip)
    prefetch_block(cells, cx, cy, ncx, ncy)  # every event predicts i
    if strip:
        prefetch(cand, i)
    if d[i].kind == COLLISION:
        j = d[i].partner
        prefetch(etime, j)
        prefetch_queue_path(q, leaf_base, j)
    return w


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def prefetch_partner(d, cells, j, ncx, ncy):
    """Before the first prediction of a collision: the cells and neighbours the partner's
    prediction will read (N = 10^6 +5%)."""
    prefetch_block(cells, d[j].cx, d[j].cy, ncx, ncy)
    prefetch_neighbours(d, cells, np.int64(d[j].cx), np.int64(d[j].cy), ncx, ncy)


# --------------------------------------------------------------------- the event loop
@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def advance(d, i, t):
    """Bring disk i to time t (disks move lazily)."""
    lag = t - d[i].t
    d[i].x += d[i].vx * lag
    d[i].y += d[i].vy * lag
    d[i].t = t


@njit(cache=True, error_model="numpy", _nrt=False)
def run_segment(n_stop, state, space, queue, ledger, record):
    """Process events until tally[T_STEP] == n_stop, or an early stop (see status codes):
    pop the earliest event; if stale, re-predict it and go on; else bring the disks
    involved to now and apply the rule (collision | wall | cell crossing); predict their
    next events and update the queue; at each step, observe. From N = PREFETCH_FROM_N on,
    the pipeline's prefetches (large-N pipeline, above) run beside it and change no
    result."""
    d, etime, image, cand = state.disks, state.event_times, state.image, state.candidate
    lists, centre = state.lists, state.centre
    cells, near = space.cells, space.near
    q, qslot, leaf_base = queue.tree, queue.qslot, queue.leaf_base
    design, count_walls = space.grid[G_QUEUE], space.grid[G_COUNT_WALLS]
    clock, tally = ledger.clock, ledger.tally
    geo, rule = geometry_of(space), rule_of(space)
    n = d.shape[0]
    far = n >= PREFETCH_FROM_N
    ahead = far and design == TREE  # the pipeline reads its guesses off the tree
    det = load_detectors(clock)
    span_now = stall_span_now(n, clock[C_ENERGY])
    t = clock[C_TIME]
    w = 0  # the likely next event's disk (for its third prefetch wave)
    while True:
        i = q[1].disk
        t_event = q[1].time
        if t_event == np.inf:
            return stop(NO_EVENTS, t, det, clock)
        if far:
            w = prefetch_popped(d, etime, q, cells, cand, leaf_base, i, ahead, geo.ncx, geo.ncy)
        kind = d[i].kind
        j = d[i].partner  # the partner disk (COLLISION), the side (WALL, CELL)
        if kind == COLLISION and d[j].count != d[i].pcount:
            # Stale: the partner changed course since. Re-predict i from that moment; not an
            # event, so neither the clock nor the detectors see it.
            tally[T_STALE] += 1
            advance(d, i, t_event)
            predict_any(i, t_event, d, etime, cells, near, geo, cand, lists, centre)
            if ahead:
                prefetch_third_wave(d, cells, w, cand.shape[0] > 0, geo.ncx, geo.ncy)
            queue_update(q, qslot, leaf_base, design, etime, i)
            continue
        det = watch_stall(det, t_event, span_now)
        if det.stall_events > stall_limit(n):
            return stop(STALLED, t, det, clock)
        t = t_event
        tally[T_EVENTS] += 1
        tally[T_LAST_I] = i
        advance(d, i, t)
        if kind == COLLISION:
            advance(d, j, t)
            if far:
                prefetch_partner(d, cells, j, geo.ncx, geo.ncy)
            collide_disks(state, i, j, t, geo, rule, clock)
            record_pair(record.pairs, tally[T_DISK], i, j)
            tally[T_DISK] += 1
            tally[T_LAST_J] = j
        elif kind == WALL:
            reflect(d, i, j, clock)
            tally[T_WALL] += 1
            tally[T_LAST_J] = -1 - j
        elif kind == SHELL:
            status = rebuild_list(i, d, image, cells, lists, centre, geo)
            if status != DONE:
                return stop(status, t, det, clock)
            tally[T_REBUILD] += 1
        elif cross_cell(d, i, j, image, cells, geo):
            tally[T_CELL] += 1
        else:
            return stop(CELL_FULL, t, det, clock)
        # The two disks of a collision in one pass with lists and the strip; a stale
        # candidate would only come back as a stale event: predict in full now.
        if kind == COLLISION and lists.shape[0] > 0:
            predict_listed_pair(i, j, t, d, etime, geo, lists, centre)
        elif kind == COLLISION and cand.shape[0] > 0:
            predict_strip_pair(i, j, t, d, etime, cells, near, geo, cand)
        elif kind == CELL and cand.shape[0] > 0 and (d[cand[i].partner].count
                                                     == cand[i].pcount):
            predict_crossed(i, t, d, etime, cells, geo, cand, j)
        else:
            predict_any(i, t, d, etime, cells, near, geo, cand, lists, centre)
        if ahead:
            prefetch_third_wave(d, cells, w, cand.shape[0] > 0, geo.ncx, geo.ncy)
        if kind == COLLISION:
            if lists.shape[0] == 0 and cand.shape[0] == 0:
                predict(j, t, d, etime, cells, near, geo, cand)
            queue_update_pair(q, qslot, leaf_base, design, etime, i, j)
        else:
            queue_update(q, qslot, leaf_base, design, etime, i)
        stepped = kind == COLLISION or (kind == WALL and count_walls == 1)
        det = watch_idle(det, stepped)
        if not stepped:
            if det.idle_events > idle_limit(n):
                return stop(NO_PROGRESS, t, det, clock)
            continue
        tally[T_STEP] += 1
        if clock[C_ENERGY] < clock[C_RESUM_BELOW]:
            span_now = stall_span_now(n, resum_energy(state, clock, rule.moment_of_inertia))
        observe(tally[T_STEP], t, state, space, clock, record)
        if tally[T_STEP] >= n_stop:
            return stop(DONE, t, det, clock)
        if clock[C_ENERGY] < clock[C_LOG_STOP_ENERGY]:
            return stop(LOG_DROP, t, det, clock)


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def resum_energy(state, clock, kappa):
    """E_running = E_0 - sum(losses) carries an absolute error ~ 1e-16 E_0, so its relative
    error grows like E_0 / E. Re-summing from the velocities each time E falls by a factor
    e keeps log E exact to ~1e-14 (rough disks: its rotational part too)."""
    energy = translational_energy(state) + resum_rotation(state.spin, kappa, clock)
    clock[C_ENERGY] = energy
    clock[C_ENERGY_COMP] = 0.0
    clock[C_RESUM_BELOW] = energy * RESUM_FACTOR
    return energy
