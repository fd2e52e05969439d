"""The event loop and everything it calls, compiled by numba.

All hot kernels live in this one module on purpose: numba's on-disk cache checks only the
source file of the function it compiled, so a kernel calling an edited function in another
file would silently run the stale machine code.

The algorithm (one predicted event per disk, as in Rapaport's and Smallenburg's codes):
- each disk i holds its earliest predicted event (collision with j, wall hit, or crossing
  into a neighbouring cell) in ev_time/ev_kind/ev_partner;
- the event queue gives the earliest event in O(1) and is updated in O(log N) when a
  disk's event changes: a tournament tree (default) or a binary heap, both ordered by
  (time, disk index), so both pop exactly the same sequence of events;
- a collision prediction stores the partner's collision counter; if the partner collided
  since, the event is stale and the disk re-predicts at that moment (any earlier event of
  it with a changed partner was found by that partner itself);
- disks are moved lazily: pos[i] is the position at the disk's local time tloc[i].

Notation (MODEL.md): g = v_i - v_j, n the unit vector from i to j, r the normal and e the
tangential restitution. Radius a = 1, so contact distance sigma = 2.
"""

import math

import numpy as np
from numba import njit

RADIUS = 1.0
SIGMA2 = 4.0  # squared contact distance (2a)^2

# Event kinds.
COLLISION = 0
WALL = 1
CELL = 2
NO_EVENT = 3
# Directions for walls and cell crossings.
LEFT, RIGHT, BOTTOM, TOP = 0, 1, 2, 3

# Why run_segment returned.
DONE = 0  # reached the requested step
LOG_DROP = 1  # energy fell enough that velocities should be renormalised
STALLED = 2  # too many consecutive events without time advancing (jammed or collapsing)
NO_EVENTS = 3  # no disk will ever move into anything (e.g. all velocities zero)
NO_PROGRESS = 4  # many events but no step (e.g. a single disk with count_walls off)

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
CLOCK_SIZE = 16
RESUM_FACTOR = math.exp(-1.0)
IDLE_LEAK = 10000
STALL_SPAN = 1e-12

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
TALLY_SIZE = 9

# Slots of the int64 "grid" array: ncx, ncy, periodic, count_walls, queue design.
# Slots of the float64 "box" array: width, height, cell width, cell height, e, r.


# --------------------------------------------------------------------- collision rule
@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def collide(vel, i, j, nx, ny, e, r):
    """Apply the collision rule to disks i, j with unit normal n (from i to j).

    v_i' = v_i - (1+r)/2 g_n - (1-e)/2 g_t,  v_j' = v_j + (same): momentum is conserved
    exactly. Returns (energy lost, normal approach speed g.n).
    """
    gx = vel[i, 0] - vel[j, 0]
    gy = vel[i, 1] - vel[j, 1]
    gn = gx * nx + gy * ny
    gnx = gn * nx
    gny = gn * ny
    gtx = gx - gnx
    gty = gy - gny
    cn = 0.5 * (1.0 + r)
    ct = 0.5 * (1.0 - e)
    dvx = cn * gnx + ct * gtx
    dvy = cn * gny + ct * gty
    vel[i, 0] -= dvx
    vel[i, 1] -= dvy
    vel[j, 0] += dvx
    vel[j, 1] += dvy
    loss = 0.25 * (1.0 - r * r) * gn * gn + 0.25 * (1.0 - e * e) * (gtx * gtx + gty * gty)
    return loss, gn


# --------------------------------------------------------------------- prediction
@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def pair_time(dx, dy, dvx, dvy):
    """Time until two disks at separation (dx, dy) = r_i - r_j touch; inf if never.

    A pair collides only while approaching (b < 0). The stable root c / (-b + sqrt(D))
    avoids cancellation for near-grazing pairs. Round-off policy: an approaching pair that
    already overlaps (c <= 0) collides now (dt = 0); the collision makes it recede, so this
    can neither tunnel nor loop.
    """
    b = dx * dvx + dy * dvy
    if b >= 0.0:
        return np.inf
    c = dx * dx + dy * dy - SIGMA2
    if c <= 0.0:
        return 0.0
    a = dvx * dvx + dvy * dvy
    disc = b * b - a * c
    if disc <= 0.0:
        return np.inf
    return c / (-b + math.sqrt(disc))


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def predict(i, t, pos, vel, tloc, counts, cell_of, head, nxt,
            width, height, cw, ch, ncx, ncy, periodic,
            ev_time, ev_kind, ev_partner, ev_pcount):
    """Find disk i's earliest event after time t (disk i must be at time t).

    The box and grid come as scalars (the caller keeps them in registers: loads from the
    box/grid arrays could not be hoisted past the stores into the state arrays)."""
    x = pos[i, 0]
    y = pos[i, 1]
    vx = vel[i, 0]
    vy = vel[i, 1]
    c = cell_of[i]
    cx = c % ncx
    cy = c // ncx

    # Leaving the cell, or a wall in the outermost cells. A disk slightly outside its cell
    # by round-off gets dt = 0 and crosses at once.
    best = np.inf
    kind = NO_EVENT
    partner = -1
    if vx > 0.0:
        if cx == ncx - 1 and periodic == 0:
            dt, k = (width - RADIUS - x) / vx, WALL
        else:
            dt, k = ((cx + 1) * cw - x) / vx, CELL
        best, kind, partner = max(dt, 0.0), k, RIGHT
    elif vx < 0.0:
        if cx == 0 and periodic == 0:
            dt, k = (RADIUS - x) / vx, WALL
        else:
            dt, k = (cx * cw - x) / vx, CELL
        best, kind, partner = max(dt, 0.0), k, LEFT
    if vy > 0.0:
        if cy == ncy - 1 and periodic == 0:
            dt, k = (height - RADIUS - y) / vy, WALL
        else:
            dt, k = ((cy + 1) * ch - y) / vy, CELL
        dt = max(dt, 0.0)
        if dt < best:
            best, kind, partner = dt, k, TOP
    elif vy < 0.0:
        if cy == 0 and periodic == 0:
            dt, k = (RADIUS - y) / vy, WALL
        else:
            dt, k = (cy * ch - y) / vy, CELL
        dt = max(dt, 0.0)
        if dt < best:
            best, kind, partner = dt, k, BOTTOM

    # Collisions with disks in the 3x3 block of cells (cells are at least one diameter).
    for ddy in range(-1, 2):
        ky = cy + ddy
        shift_y = 0.0
        if ky < 0:
            if periodic == 0:
                continue
            ky += ncy
            shift_y = -height
        elif ky >= ncy:
            if periodic == 0:
                continue
            ky -= ncy
            shift_y = height
        for ddx in range(-1, 2):
            kx = cx + ddx
            shift_x = 0.0
            if kx < 0:
                if periodic == 0:
                    continue
                kx += ncx
                shift_x = -width
            elif kx >= ncx:
                if periodic == 0:
                    continue
                kx -= ncx
                shift_x = width
            j = head[ky * ncx + kx]
            while j >= 0:
                if j != i:
                    lag = t - tloc[j]
                    dx = x - (pos[j, 0] + vel[j, 0] * lag + shift_x)
                    dy = y - (pos[j, 1] + vel[j, 1] * lag + shift_y)
                    dt = pair_time(dx, dy, vx - vel[j, 0], vy - vel[j, 1])
                    if dt < best:
                        best, kind, partner = dt, COLLISION, j
                j = nxt[j]

    ev_time[i] = t + best
    ev_kind[i] = kind
    ev_partner[i] = partner
    ev_pcount[i] = counts[partner] if kind == COLLISION else 0


# --------------------------------------------------------------------- event queue
# Both designs keep (event time, disk index) pairs in the rows of one float64 array `q`
# (the index is exact as a float), ordered by time with ties to the lower index, so the
# earliest event is always row 1 and both designs pop the same sequence.
def queue_rows(n):
    """Rows of `q`: a tournament tree over leaf_base >= n leaves (a heap uses rows 1..n)."""
    return 2 * leaf_base_for(n)


def leaf_base_for(n):
    return 1 << max(1, (n - 1).bit_length())


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def earlier(ta, ia, tb, ib):
    return (ta < tb) | ((ta == tb) & (ia < ib))


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def tree_match(q, node, t, w):
    """Play the match of `node` (holding (t, w)) against its sibling and store the winner in
    the parent: reads only the sibling row (no indirection) and compiles to selects."""
    st = q[node ^ 1, 0]
    sw = q[node ^ 1, 1]
    sibling_wins = earlier(st, sw, t, w)
    t = st if sibling_wins else t
    w = sw if sibling_wins else w
    node >>= 1
    q[node, 0] = t
    q[node, 1] = w
    return node, t, w


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def tree_update(q, leaf_base, i, t):
    """Tournament tree: disk i's leaf is row leaf_base + i, each node holds the winner of
    its two children. Replay the matches from i's leaf to the root."""
    node = leaf_base + i
    w = float(i)
    q[node, 0] = t
    q[node, 1] = w
    while node > 1:
        node, t, w = tree_match(q, node, t, w)


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def tree_update_pair(q, leaf_base, i, ti, j, tj):
    """Both colliding disks' new events: replay the two paths up to where they meet, then
    the common path once. Leaves the tree exactly as two tree_update calls would (every
    node holds the earliest (time, disk) of its subtree), with fewer matches."""
    a = leaf_base + i
    b = leaf_base + j
    wa = float(i)
    wb = float(j)
    q[a, 0] = ti
    q[a, 1] = wa
    q[b, 0] = tj
    q[b, 1] = wb
    while (a >> 1) != (b >> 1):  # both leaves are at the same depth
        a, ti, wa = tree_match(q, a, ti, wa)
        b, tj, wb = tree_match(q, b, tj, wb)
    # a and b are now siblings: their match, then the common path to the root.
    node, t, w = tree_match(q, a, ti, wa)
    while node > 1:
        node, t, w = tree_match(q, node, t, w)


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def heap_place(q, qslot, s, t, w):
    q[s, 0] = t
    q[s, 1] = w
    qslot[int(w)] = s


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def heap_update(q, qslot, i, t):
    """Binary heap in rows 1..n (children of row s: 2s and 2s + 1); disk i sits in row
    qslot[i]. Move its entry up if its time fell, else down."""
    n = qslot.shape[0]
    s = qslot[i]
    w = float(i)
    if earlier(t, w, q[s, 0], w):
        while s > 1 and earlier(t, w, q[s >> 1, 0], q[s >> 1, 1]):
            heap_place(q, qslot, s, q[s >> 1, 0], q[s >> 1, 1])
            s >>= 1
    else:
        while 2 * s <= n:
            c = 2 * s
            if c < n and earlier(q[c + 1, 0], q[c + 1, 1], q[c, 0], q[c, 1]):
                c += 1
            if not earlier(q[c, 0], q[c, 1], t, w):
                break
            heap_place(q, qslot, s, q[c, 0], q[c, 1])
            s = c
    heap_place(q, qslot, s, t, w)


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def queue_update(q, qslot, leaf_base, queue, i, t):
    """Disk i's next event is now at time t."""
    if queue == TREE:
        tree_update(q, leaf_base, i, t)
    else:
        heap_update(q, qslot, i, t)


@njit(cache=True, error_model="numpy", _nrt=False)
def queue_build(q, qslot, leaf_base, queue, ev_time, n):
    if queue == TREE:
        for k in range(leaf_base):
            q[leaf_base + k, 0] = ev_time[k] if k < n else np.inf  # padding never wins
            q[leaf_base + k, 1] = k
        for node in range(leaf_base - 1, 0, -1):
            a = 2 * node
            c = a + 1 if earlier(q[a + 1, 0], q[a + 1, 1], q[a, 0], q[a, 1]) else a
            q[node, 0] = q[c, 0]
            q[node, 1] = q[c, 1]
    else:
        q[0, 0] = -np.inf  # unused
        for k in range(n):
            heap_place(q, qslot, k + 1, ev_time[k], k)
        for s in range(n // 2, 0, -1):  # Floyd's heapify: sift each parent down
            heap_update(q, qslot, int(q[s, 1]), q[s, 0])


# --------------------------------------------------------------------- cell grid
@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def cell_insert(i, c, cell_of, head, nxt, prv):
    nxt[i] = head[c]
    prv[i] = -1
    if head[c] >= 0:
        prv[head[c]] = i
    head[c] = i
    cell_of[i] = c


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def cell_remove(i, cell_of, head, nxt, prv):
    if prv[i] >= 0:
        nxt[prv[i]] = nxt[i]
    else:
        head[cell_of[i]] = nxt[i]
    if nxt[i] >= 0:
        prv[nxt[i]] = prv[i]


@njit(cache=True, error_model="numpy", _nrt=False)
def grid_build(pos, box, grid, cell_of, head, nxt, prv):
    head[:] = -1
    ncx, ncy = grid[0], grid[1]
    for i in range(pos.shape[0]):
        cx = min(max(int(math.floor(pos[i, 0] / box[2])), 0), ncx - 1)
        cy = min(max(int(math.floor(pos[i, 1] / box[3])), 0), ncy - 1)
        cell_insert(i, cy * ncx + cx, cell_of, head, nxt, prv)


# --------------------------------------------------------------------- renormalisation
@njit(cache=True, error_model="numpy", _nrt=False)
def renormalise(pos, vel, tloc, tlast, clock, target_energy):
    """Bring every disk to now, restart the clock at 0 and rescale velocities.

    The scale factor is a power of two, so rescaling is exact and the event sequence is
    unchanged (hard-disk dynamics does not depend on the speed scale). The running energy
    is re-summed from the velocities so round-off cannot accumulate across segments.
    """
    t = clock[C_TIME]
    for i in range(pos.shape[0]):
        lag = t - tloc[i]
        pos[i, 0] += vel[i, 0] * lag
        pos[i, 1] += vel[i, 1] * lag
        tloc[i] = 0.0
    energy = 0.0
    for i in range(vel.shape[0]):
        energy += 0.5 * (vel[i, 0] * vel[i, 0] + vel[i, 1] * vel[i, 1])
    scale = 1.0
    if energy > 0.0:
        scale = 2.0 ** round(0.5 * math.log2(target_energy / energy))
    for i in range(vel.shape[0]):
        vel[i, 0] *= scale
        vel[i, 1] *= scale
    for i in range(tlast.shape[0]):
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
def predict_all(pos, vel, tloc, counts, cell_of, head, nxt, box, grid,
                ev_time, ev_kind, ev_partner, ev_pcount, q, qslot, leaf_base, t):
    n = pos.shape[0]
    for i in range(n):
        predict(i, t, pos, vel, tloc, counts, cell_of, head, nxt,
                box[0], box[1], box[2], box[3], grid[0], grid[1], grid[2],
                ev_time, ev_kind, ev_partner, ev_pcount)
    queue_build(q, qslot, leaf_base, grid[4], ev_time, n)


# --------------------------------------------------------------------- observers
@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def observe(step, t, pos, vel, tloc, image, box, clock, obs,
            log_e, snap_pos, snap_vel, snap_unit, snap_log_e, trace_disks, trace_vel, trace_unit):
    """Record what was asked for at this step. obs = [log stride, snapshot every, start,
    trace every, start]; 0 disables. Recording never changes the state (positions are
    extrapolated into the output), so observers cannot perturb a trajectory."""
    stride = obs[0]
    if stride > 0 and step % stride == 0:
        log_e[step // stride] = math.log(clock[C_ENERGY]) + 2.0 * clock[C_LOG_UNIT]
    every = obs[1]
    if every > 0 and step >= obs[2] and (step - obs[2]) % every == 0:
        k = (step - obs[2]) // every
        if k < snap_pos.shape[0]:
            width, height = box[0], box[1]
            for i in range(pos.shape[0]):
                lag = t - tloc[i]
                snap_pos[k, i, 0] = pos[i, 0] + vel[i, 0] * lag + image[i, 0] * width
                snap_pos[k, i, 1] = pos[i, 1] + vel[i, 1] * lag + image[i, 1] * height
                snap_vel[k, i, 0] = vel[i, 0]
                snap_vel[k, i, 1] = vel[i, 1]
            snap_unit[k] = clock[C_LOG_UNIT]
            snap_log_e[k] = math.log(clock[C_ENERGY]) + 2.0 * clock[C_LOG_UNIT]
    every = obs[3]
    if every > 0 and step >= obs[4] and (step - obs[4]) % every == 0:
        k = (step - obs[4]) // every
        if k < trace_vel.shape[0]:
            for d in range(trace_disks.shape[0]):
                trace_vel[k, d, 0] = vel[trace_disks[d], 0]
                trace_vel[k, d, 1] = vel[trace_disks[d], 1]
            trace_unit[k] = clock[C_LOG_UNIT]


# --------------------------------------------------------------------- the event loop
@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def save_detectors(clock, stall_from, stall_span, stall_events, idle_events):
    """Keep the detectors' state across calls, so progress stops cannot hide a stall."""
    clock[C_STALL_FROM] = stall_from
    clock[C_STALL_SPAN] = stall_span
    clock[C_STALL_EVENTS] = stall_events
    clock[C_IDLE_EVENTS] = idle_events



@njit(cache=True, error_model="numpy", _nrt=False)
def run_segment(n_stop, pos, vel, tloc, tlast, counts, image, cell_of, head, nxt, prv,
                ev_time, ev_kind, ev_partner, ev_pcount, q, qslot, leaf_base,
                box, grid, clock, tally, obs, log_e, snap_pos, snap_vel, snap_unit,
                snap_log_e, trace_disks, trace_vel, trace_unit, pairs):
    """Process events until tally[T_STEP] == n_stop, or an early stop (see status codes).

    Pop the earliest event, bring the disks involved to now, apply the rule, predict
    their next events, update the queue. Nothing else happens per event.
    """
    width, height, cw, ch = box[0], box[1], box[2], box[3]
    e, r, tc = box[4], box[5], box[6]
    ncx, ncy, periodic, count_walls, queue = grid[0], grid[1], grid[2], grid[3], grid[4]
    n = pos.shape[0]
    # Stall detector: more than stall_limit events within STALL_SPAN (in units of a/v_rms)
    # means time has stopped (a jammed packing or inelastic collapse).
    stall_from = clock[C_STALL_FROM]
    stall_span = clock[C_STALL_SPAN]
    stall_events = int(clock[C_STALL_EVENTS])
    stall_limit = 1000 + 10 * n
    # Leaky bucket of events that are not steps: it trips when a run averages more than
    # IDLE_LEAK such events per step for long (a lone disk, or streams that never meet).
    idle_events = int(clock[C_IDLE_EVENTS])
    idle_limit = 1000000 + 1000 * n
    t = clock[C_TIME]
    while True:
        t_event = q[1, 0]
        i = int(q[1, 1])
        if t_event == np.inf:
            save_detectors(clock, stall_from, stall_span, stall_events, idle_events)
            clock[C_TIME] = t
            return NO_EVENTS
        kind = ev_kind[i]
        if kind == COLLISION:
            j = ev_partner[i]
            if counts[j] != ev_pcount[i]:
                # Stale: the partner changed course. Re-predict i from that moment.
                tally[T_STALE] += 1
                lag = t_event - tloc[i]
                pos[i, 0] += vel[i, 0] * lag
                pos[i, 1] += vel[i, 1] * lag
                tloc[i] = t_event
                predict(i, t_event, pos, vel, tloc, counts, cell_of, head, nxt, width, height,
                        cw, ch, ncx, ncy, periodic, ev_time, ev_kind, ev_partner, ev_pcount)
                queue_update(q, qslot, leaf_base, queue, i, ev_time[i])
                continue
        if t_event - stall_from <= stall_span:
            stall_events += 1
            if stall_events > stall_limit:
                save_detectors(clock, stall_from, stall_span, stall_events, idle_events)
                clock[C_TIME] = t
                return STALLED
        else:
            stall_from = t_event
            stall_span = STALL_SPAN * math.sqrt(n / (2.0 * clock[C_ENERGY]))
            stall_events = 0
        t = t_event
        tally[T_EVENTS] += 1
        tally[T_LAST_I] = i
        lag = t - tloc[i]
        pos[i, 0] += vel[i, 0] * lag
        pos[i, 1] += vel[i, 1] * lag
        tloc[i] = t
        stepped = False
        if kind == COLLISION:
            j = ev_partner[i]
            tally[T_LAST_J] = j
            lag = t - tloc[j]
            pos[j, 0] += vel[j, 0] * lag
            pos[j, 1] += vel[j, 1] * lag
            tloc[j] = t
            dx = pos[j, 0] - pos[i, 0]
            dy = pos[j, 1] - pos[i, 1]
            if periodic == 1:
                if dx > 0.5 * width:
                    dx -= width
                elif dx < -0.5 * width:
                    dx += width
                if dy > 0.5 * height:
                    dy -= height
                elif dy < -0.5 * height:
                    dy += height
            dist = math.sqrt(dx * dx + dy * dy)
            r_now = r
            if tc > 0.0 and r < 1.0:
                # TC model (Luding & McNamara 1998): a disk that collided less than tc ago
                # collides elastically in the normal direction, which stops inelastic
                # collapse. tc is in units of a / v_rms of the current state.
                tc_now = tc * math.sqrt(n / (2.0 * clock[C_ENERGY]))
                if t - tlast[i] < tc_now or t - tlast[j] < tc_now:
                    r_now = 1.0
            tlast[i] = t
            tlast[j] = t
            loss, gn = collide(vel, i, j, dx / dist, dy / dist, e, r_now)
            counts[i] += 1
            counts[j] += 1
            # Kahan-compensated running energy: no drift within a segment.
            y = -loss - clock[C_ENERGY_COMP]
            total = clock[C_ENERGY] + y
            clock[C_ENERGY_COMP] = (total - clock[C_ENERGY]) - y
            clock[C_ENERGY] = total
            clock[C_VIRIAL] += 2.0 * 0.5 * (1.0 + r_now) * abs(gn)
            if pairs.shape[0] > 0 and tally[T_DISK] < pairs.shape[0]:
                pairs[tally[T_DISK], 0] = min(i, j)
                pairs[tally[T_DISK], 1] = max(i, j)
            tally[T_DISK] += 1
            tally[T_STEP] += 1
            stepped = True
            predict(i, t, pos, vel, tloc, counts, cell_of, head, nxt, width, height, cw, ch,
                    ncx, ncy, periodic, ev_time, ev_kind, ev_partner, ev_pcount)
            predict(j, t, pos, vel, tloc, counts, cell_of, head, nxt, width, height, cw, ch,
                    ncx, ncy, periodic, ev_time, ev_kind, ev_partner, ev_pcount)
            if queue == TREE:
                tree_update_pair(q, leaf_base, i, ev_time[i], j, ev_time[j])
            else:
                heap_update(q, qslot, i, ev_time[i])
                heap_update(q, qslot, j, ev_time[j])
        elif kind == WALL:
            side = ev_partner[i]
            axis = 0 if side <= RIGHT else 1
            clock[C_WALL_IMPULSE + side] += 2.0 * abs(vel[i, axis])
            vel[i, axis] = -vel[i, axis]
            counts[i] += 1
            tally[T_WALL] += 1
            tally[T_LAST_J] = -1 - side
            if count_walls == 1:
                tally[T_STEP] += 1
                stepped = True
            predict(i, t, pos, vel, tloc, counts, cell_of, head, nxt, width, height, cw, ch,
                    ncx, ncy, periodic, ev_time, ev_kind, ev_partner, ev_pcount)
            queue_update(q, qslot, leaf_base, queue, i, ev_time[i])
        else:
            side = ev_partner[i]
            c = cell_of[i]
            cx = c % ncx
            cy = c // ncx
            if side == RIGHT:
                cx += 1
                if cx == ncx:
                    cx = 0
                    pos[i, 0] -= width
                    image[i, 0] += 1
            elif side == LEFT:
                cx -= 1
                if cx < 0:
                    cx = ncx - 1
                    pos[i, 0] += width
                    image[i, 0] -= 1
            elif side == TOP:
                cy += 1
                if cy == ncy:
                    cy = 0
                    pos[i, 1] -= height
                    image[i, 1] += 1
            else:
                cy -= 1
                if cy < 0:
                    cy = ncy - 1
                    pos[i, 1] += height
                    image[i, 1] -= 1
            cell_remove(i, cell_of, head, nxt, prv)
            cell_insert(i, cy * ncx + cx, cell_of, head, nxt, prv)
            tally[T_CELL] += 1
            predict(i, t, pos, vel, tloc, counts, cell_of, head, nxt, width, height, cw, ch,
                    ncx, ncy, periodic, ev_time, ev_kind, ev_partner, ev_pcount)
            queue_update(q, qslot, leaf_base, queue, i, ev_time[i])

        if stepped:
            idle_events = max(0, idle_events - IDLE_LEAK)
            step = tally[T_STEP]
            if clock[C_ENERGY] < clock[C_RESUM_BELOW]:
                # E_running = E_0 - sum(losses) carries an absolute error ~ 1e-16 E_0, so
                # its relative error grows like E_0 / E. Re-summing from the velocities
                # each time E falls by a factor e keeps log E exact to ~1e-14.
                energy = 0.0
                for k in range(n):
                    energy += 0.5 * (vel[k, 0] * vel[k, 0] + vel[k, 1] * vel[k, 1])
                clock[C_ENERGY] = energy
                clock[C_ENERGY_COMP] = 0.0
                clock[C_RESUM_BELOW] = energy * RESUM_FACTOR
            observe(step, t, pos, vel, tloc, image, box, clock, obs, log_e, snap_pos,
                    snap_vel, snap_unit, snap_log_e, trace_disks, trace_vel, trace_unit)
            if step >= n_stop:
                save_detectors(clock, stall_from, stall_span, stall_events, idle_events)
                clock[C_TIME] = t
                return DONE
            if clock[C_ENERGY] < clock[C_LOG_STOP_ENERGY]:
                save_detectors(clock, stall_from, stall_span, stall_events, idle_events)
                clock[C_TIME] = t
                return LOG_DROP
        else:
            idle_events += 1
            if idle_events > idle_limit:
                save_detectors(clock, stall_from, stall_span, stall_events, idle_events)
                clock[C_TIME] = t
                return NO_PROGRESS
