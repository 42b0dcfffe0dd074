"""
The margin model: every margin of a pose, declared once, and what "proved clear" means.

A pose has three kinds of geometric margin *item*, always in this order; an item's index is
its place. Each measures a length in the frame's units, is *touching* (in violation) by its
contact rule, and has a lever of a turn:

- ``LENGTH`` of wire i, index i: ``min(l_i - l_min,i, l_max,i - l_i)``; touching below 0;
  lever ``|b_i|``;
- ``PAIR`` k of wires i and j, index n + k: the distance between the two wire segments less
  ``wire_diameter``; touching at most ``PAIR_CONTACT`` x the robot's scale; lever
  ``max(|b_i|, |b_j|, |b_i - b_j|)``. A *shared* pair, whose attachments coincide (within
  ``RELATIVE_TOLERANCE`` x the scale: a point mass, wires tied at one point), always meets
  at B: its distance is instead the smaller distance from one wire's anchor to the other
  wire, ``min(dist(A_i, [A_j, B_j]), dist(A_j, [A_i, B_i]))``, less ``wire_diameter``. It is
  0 exactly when the shorter wire lies along the longer, B in line with the anchors beyond
  one of them: the two rays of a parallel pair's region (§3: e = 0). Same contact rule and
  lever;
- ``BODY`` row r (the end-effector first, then the obstacles), wire i, index n + p + r n + i:
  the distance from the wire's free end to its region T (§4); touching at most
  ``BODY_CONTACT`` x the body's bounding diagonal; lever ``|A_i - C|`` for the end-effector,
  ``|b_i|`` for an obstacle.

With the tension analysis on, one more item comes last, index n + p + b n:

- ``TENSION``, the capacity margin in N (``tensions.capacity``); in violation below 0 (not
  held) or when W is singular; its rate over a motion is ``tensions.capacity.margin_rate``
  (from the levers |b_k|, the wires' lengths and the tension limits), and it is proved held
  beyond its own allowance in N, ``CAPACITY_ALLOWANCE``. The path check proves it with the
  others; the fixed-orientation workspace proves boxes held or not held by a first-order
  bound of its own (``tensions.capacity.tensions_on_box``); the total workspace does not
  take it yet.

Each geometric margin is 1-Lipschitz in the points it measures: the attachment point
B_i = C + R b_i (a length, an obstacle), every point of the two wires (a pair: the point at
t of wire i is ``A_i + t (B_i - A_i)``), or the anchor seen from the platform
``R^T (A_i - C)`` (the end-effector). A move of C by at most h with a turn of R by an angle
a moves those points by at most ``h + chord(a) lever`` (``chord(a) = 2 sin(a/2) <= a``): the
lever of a pair is the largest ``|t b_i - u b_j|`` over t, u in [0, 1], reached at a corner,
and the gap between its closest points moves by ``(t - u)`` times C's move, at most C's
move (a shared pair's distance is from the point t = 0 of one wire to the other wire: the
same bound). An end-effector item's lever is ``|A_i - C|`` at the C it is taken at: over a box of C
it grows by the box's own half diagonal (``ANCHORED``).

**Proved clear.** A proof bounds an item's margin from below over a set of poses (a piece of
path, a box of C, a box of orientations) by L, computed in floating point. The item is
*proved clear* on the set when ``L > limit + allowance`` (``proved_clear``): the limit is the
item's contact limit above, and the allowance is ``PROOF_ALLOWANCE`` x the robot's scale,
some thousands of units in the last place of every length involved: it covers the rounding
of the evaluation that judges a pose (a few units per operation, a few dozen operations)
and of the proof's own bound, so that a point proved clear is never judged touching by
``evaluation.evaluate_into``, contact band included. Every proof of the package (the path
check, the look-ahead, the orientation margin, the fixed and the total workspace) decides by
this rule, and so do their closed-form tests of length limits on boxes (``lengths_on_box``).
"""

import math

import numpy as np

from wire_interference.analysis.states import Labelled
from wire_interference.geometry.jit import kernel
from wire_interference.geometry.tolerances import (MESH_TOLERANCE, PROOF_ALLOWANCE,
                                                   RELATIVE_TOLERANCE)


class Item(Labelled):
    """The kinds of margin item, in their order in a pose."""

    LENGTH = 0
    PAIR = 1
    BODY = 2
    TENSION = 3


#: The contact rules: two wires touch when their distance is at most PAIR_CONTACT x the
#: robot's scale; a wire touches a body when its free end is within BODY_CONTACT x the body's
#: bounding diagonal of its region (and a length is out of its limits below 0).
PAIR_CONTACT = RELATIVE_TOLERANCE
BODY_CONTACT = MESH_TOLERANCE


class ItemTable:
    """
    The items of one robot (module documentation): limits and levers, by index.

    ``limits`` (items,) the contact limit of each item, ``levers`` (items,) its lever of a
    turn (0 for an ANCHORED one, whose lever is ``|A_i - C|``), ``anchored`` (items,) int64,
    1 for the end-effector's items; ``shared`` (p,) int64, 1 for a shared pair (module doc);
    ``allowance`` the proof allowance; ``n``, ``p``, ``b``;
    ``count`` the geometric items, ``tension`` whether the TENSION item follows them.
    """

    def __init__(self, robot, body_diagonals, platform_rows):
        n, p, b = robot.wire_count, len(robot.pairs), len(body_diagonals)
        self.n, self.p, self.b = n, p, b
        self.count = n + p + b * n
        reach = np.linalg.norm(robot.attachments, axis=1)
        pairs = np.array(robot.pairs, dtype=np.int64).reshape(-1, 2)
        apart = np.linalg.norm(robot.attachments[pairs[:, 0]] - robot.attachments[pairs[:, 1]],
                               axis=1)
        pair_levers = np.maximum(np.maximum(reach[pairs[:, 0]], reach[pairs[:, 1]]), apart)
        self.shared = (apart <= RELATIVE_TOLERANCE * robot.scale).astype(np.int64)
        rows = np.array([0.0 if row in platform_rows else 1.0 for row in range(b)])
        self.limits = np.concatenate([
            np.zeros(n), np.full(p, PAIR_CONTACT * robot.scale),
            np.repeat(BODY_CONTACT * np.asarray(body_diagonals, dtype=float), n)])
        self.levers = np.concatenate([reach, pair_levers, np.outer(rows, reach).ravel()])
        self.anchored = np.concatenate([np.zeros(n + p), np.repeat(1.0 - rows, n)]).astype(
            np.int64)
        self.allowance = PROOF_ALLOWANCE * robot.scale
        self.tension = robot.statics is not None

    def kind(self, item):
        """Return the Item of an index."""
        if item < self.n:
            return Item.LENGTH
        if item >= self.count:
            return Item.TENSION
        return Item.PAIR if item < self.n + self.p else Item.BODY

    def subject(self, item):
        """Return (Item, index): the wire of a length, the pair, (body row, wire), or None."""
        kind = self.kind(item)
        if kind == Item.LENGTH:
            return kind, item
        if kind == Item.PAIR:
            return kind, item - self.n
        if kind == Item.TENSION:
            return kind, None
        return kind, divmod(item - self.n - self.p, self.n)


@kernel(inline=True)
def proved_clear(bound, limit, allowance):
    """Return whether a lower bound of a margin proves its item clear (module doc)."""
    return bound > limit + allowance


@kernel(inline=True)
def touching(value, limit, is_length):
    """Return whether a margin of ``value`` is in violation: below 0, or within contact."""
    return value < limit if is_length else value <= limit


@kernel(inline=True)
def proved_touching(upper_bound, limit, allowance):
    """Return whether an upper bound of a margin proves its item touching (or outside)."""
    return upper_bound < limit - allowance


@kernel(inline=True)
def turn_lever(lever, anchored, anchor_distance):
    """Return an item's lever of a turn, ``anchor_distance`` being the largest |A_i - C|."""
    return anchor_distance if anchored else lever


@kernel(inline=True)
def displacement(h, chord_of_turn, lever, anchored):
    """
    Return how far the points an item measures move over a box of C and a turn.

    ``h`` bounds C's move from the box's centre, ``chord_of_turn`` the turn's chord, and
    ``lever`` is the item's lever at the centre (``turn_lever``); an ANCHORED item's grows by
    h over the box.
    """
    return h + chord_of_turn * (lever + h if anchored else lever)


@kernel(inline=True)
def chord(angle):
    """Return 2 sin(a/2): how far a turn by ``angle`` (radians) moves a unit vector, at most."""
    return 2.0 * math.sin(0.5 * min(angle, math.pi))


@kernel(inline=True)
def lengths_on_box(centres, min_lengths, max_lengths, low, size, allowance):
    """
    Return -1 when a length is outside its limits on the whole box, 1 when all are proved within.

    0 otherwise. At a fixed orientation wire i's length is ``|C - c_i|``, c_i = A_i - R b_i:
    the nearest and farthest points of the box from c_i are closed forms, and a limit is
    decided only beyond the proof allowance (module documentation), either way.
    """
    state = 1
    for w in range(len(centres)):
        near, far = 0.0, 0.0
        for axis in range(3):
            c, start, end = centres[w, axis], low[axis], low[axis] + size[axis]
            gap = start - c if c < start else (c - end if c > end else 0.0)
            reach = max(abs(c - start), abs(c - end))
            near += gap * gap
            far += reach * reach
        near, far = math.sqrt(near), math.sqrt(far)
        if far < min_lengths[w] - allowance or near > max_lengths[w] + allowance:
            return -1
        if not (near - min_lengths[w] > allowance and max_lengths[w] - far > allowance):
            state = 0
    return state
