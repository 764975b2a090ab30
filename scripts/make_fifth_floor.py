#!/usr/bin/env python3
"""Generate the p3dx project's own fifth-floor map and a small straight-corridor test map.

Usage:
    scripts/make_fifth_floor.py [--out maps] [--png] [--check]

Python 3 standard library only. Writes, into --out (default: maps/ beside this script's parent):

    fifth_floor.pgm          P5 PGM, 800 x 500 px at 0.05 m/px (40 x 25 m)
    fifth_floor.yaml         ROS map_server YAML (image, resolution, origin, negate, thresholds)
    fifth_floor_mission.txt  mission waypoints, `x y` metres per line, `#` comments
    corridor_test.pgm/.yaml  a 20 x 4 m map holding one straight 1.8 m corridor (tests)
    corridor_test_mission.txt

With --png also fifth_floor.png / corridor_test.png (greyscale, for looking at). With --check the
script verifies, in the configuration space of the P3-DX (obstacles and unknown inflated by
0.25 m robot radius + 0.05 m margin = 0.30 m; clearance as in p3dx::map::ConfigSpace: the
distance between pixel centres minus half a pixel), that every waypoint is free, at least
0.45 m from any non-free pixel, and that all waypoints are connected through free
configuration-space pixels; it exits non-zero otherwise.

Pixel values (trinary, Nav2 map_server semantics with negate 0): 254 free, 0 occupied,
205 unknown (outside the building). Occupancy p = (255 - v) / 255: 254 -> 0.004 < free_thresh
0.196, 0 -> 1.0 > occupied_thresh 0.65, 205 -> 0.196 which is not < 0.196, hence unknown.

World frame: metres, x right, y up, origin (0, 0) at the lower-left corner of the image; image
row 0 is the top (y = 25 m). All geometry below is given in world metres on the 0.05 m grid, so
every wall edge falls on a pixel edge (no quantisation surprises): a wall from y0 to y1 fills the
rows whose centres lie in [y0, y1).

Layout of the fifth floor (all coordinates in metres):

* Building shell: x 0.5..39.5, y 0.5..24.5, outer wall 0.15 m thick; outside is unknown.
* The lap: four corridors 1.8 m wide around a central core, corridor centre lines
  y = 5.5 (south), x = 34.5 (east), y = 19.5 (north), x = 5.5 (west). Corridor extents: south
  y 4.6..6.4, north y 18.6..20.4, west x 4.6..6.4, east x 33.6..35.4. Walls on the office side
  are 0.10 m, walls of the core 0.15 m.
* Offices along the outer side (3.85 m deep), partitions 0.10 m, doors 0.9 m; every other door
  is open (the door leaf drawn swung into the office, against the partition), the others are
  closed (wall). Corner rooms are reached through the neighbouring office. Each office has a desk.
* The core (x 6.55..33.45, y 6.55..18.45) holds: the laboratory (south-west), a meeting room
  (north-west, open door onto the west corridor), the stairwell (solid, blocked), a lift lobby
  (an open alcove on the south corridor, lift shafts solid behind closed doors), toilets (closed),
  offices along the north corridor and a server room / offices on the east corridor.
* Laboratory: x 6.55..14.55, y 6.55..12.55 (8 x 6 m), benches 0.6-0.8 m deep along its west,
  north and east walls, a short one on its south wall and a free-standing instrument rack at
  x 8.3..9.1, y 9.9..10.7. Its door is a single 0.9 m door in the core's south wall at
  x 10.05..10.95 (centre x = 10.5), onto the south corridor, as real labs have. Inflated by
  0.30 m it leaves a free band of 0.3 m (6 px), narrower than the planner's default 10 px minimum
  quadtree cell: the quadtree planner passes it by refining its cells for that leg.
* Furniture in the corridors: a filing cabinet 0.4 m deep, x 35.0..35.4, y 10.0..11.2, against
  the east corridor's outer wall (1.4 m passage left); a bench 0.4 m deep, x 15.0..17.0,
  y 20.0..20.4, in the north corridor (1.4 m passage left); a bench niche recessed into the
  south offices' wall at x 26.0..28.0 (the bench stays out of the corridor).

Mission (fifth_floor_mission.txt): start in the lab (10.5, 9.0) -> just inside the door
(10.5, 7.2) -> just outside (10.5, 5.5) -> south mid (20, 5.5) -> SE (34.5, 5.5) -> east mid
(34.5, 12.5) -> NE (34.5, 19.5) -> north mid (20, 19.5) -> NW (5.5, 19.5) -> west mid
(5.5, 12.5) -> SW (5.5, 5.5) -> the lab door again (10.5, 5.5) -> inside (10.5, 7.2) -> goal in
the lab (10.5, 9.5). A counter-clockwise lap; the robot passes the stretch of south corridor
near the lab door twice.
"""

import argparse
import os
import struct
import sys
import zlib
from collections import deque

RES = 0.05  # m/px
FREE, OCC, UNKNOWN = 254, 0, 205
INFLATION = 0.30  # m, P3-DX radius 0.25 + margin 0.05
MIN_CELL_PX = 1  # connectivity per pixel: the planner refines its quadtree cells at doors
WAYPOINT_CLEARANCE = 0.45  # m
LAB_DOOR = (10.05, 10.95)  # m, x extent of the lab door (0.9 m) in the core's south wall


class Grid:
    """A width x height image in world metres (origin lower-left, row 0 at the top)."""

    def __init__(self, width_m, height_m, fill=UNKNOWN):
        self.w = int(round(width_m / RES))
        self.h = int(round(height_m / RES))
        self.px = bytearray([fill]) * (self.w * self.h)

    def rect(self, x0, y0, x1, y1, value):
        """Fill the pixels whose centres lie in [x0, x1) x [y0, y1) (world metres)."""
        c0, c1 = int(round(x0 / RES)), int(round(x1 / RES))
        r0, r1 = self.h - int(round(y1 / RES)), self.h - int(round(y0 / RES))
        c0, c1 = max(0, min(c0, c1)), min(self.w, max(c0, c1))
        r0, r1 = max(0, min(r0, r1)), min(self.h, max(r0, r1))
        row_bytes = bytes([value]) * (c1 - c0)
        for r in range(r0, r1):
            self.px[r * self.w + c0:r * self.w + c1] = row_bytes

    def wall(self, x0, y0, x1, y1):
        self.rect(x0, y0, x1, y1, OCC)

    def free(self, x0, y0, x1, y1):
        self.rect(x0, y0, x1, y1, FREE)

    def at_world(self, x, y):
        c, r = int(x / RES), self.h - 1 - int(y / RES)
        return self.px[r * self.w + c]

    def write_pgm(self, path):
        with open(path, "wb") as f:
            f.write(b"P5\n")  # no comment line: the simplest readers stay happy
            f.write(b"%d %d\n255\n" % (self.w, self.h))
            f.write(bytes(self.px))

    def write_png(self, path):
        raw = b"".join(b"\x00" + bytes(self.px[r * self.w:(r + 1) * self.w])
                       for r in range(self.h))

        def chunk(tag, data):
            return (struct.pack(">I", len(data)) + tag + data +
                    struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF))

        with open(path, "wb") as f:
            f.write(b"\x89PNG\r\n\x1a\n")
            f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", self.w, self.h, 8, 0, 0, 0, 0)))
            f.write(chunk(b"IDAT", zlib.compress(raw, 9)))
            f.write(chunk(b"IEND", b""))


def write_yaml(path, image_name, comment):
    with open(path, "w") as f:
        f.write("# %s\n# Generated by scripts/make_fifth_floor.py; do not edit by hand.\n" % comment)
        f.write("image: %s\n" % image_name)
        f.write("mode: trinary\n")
        f.write("resolution: %.2f\n" % RES)
        f.write("origin: [0.0, 0.0, 0.0]\n")
        f.write("negate: 0\n")
        f.write("occupied_thresh: 0.65\n")
        f.write("free_thresh: 0.196\n")


def write_mission(path, header, waypoints):
    with open(path, "w") as f:
        f.write(header)
        for x, y, note in waypoints:
            f.write("%-5g %-5g  # %s\n" % (x, y, note))


# --------------------------------------------------------------------------- fifth floor

def office_row_x(g, x_walls, y_wall0, y_wall1, y_far, door_side, open_pattern):
    """Offices between vertical partitions x_walls, from the corridor wall (y_wall0..y_wall1)
    to y_far. door_side: +1 if the office lies above the corridor wall, -1 below."""
    for i in range(len(x_walls) - 1):
        xa, xb = x_walls[i], x_walls[i + 1]
        g.wall(xa, min(y_wall0, y_far), xa + 0.10, max(y_wall1, y_far))  # partition
        if i == 0 or i == len(x_walls) - 2:
            continue  # corner rooms: reached from the neighbouring office (below)
        dx0 = xa + 0.50
        if open_pattern(i):
            g.free(dx0, y_wall0, dx0 + 0.90, y_wall1)
            # door leaf, swung 90 deg into the office against the partition side
            if door_side > 0:
                g.wall(dx0 - 0.40, y_wall1, dx0 - 0.35, y_wall1 + 0.90)
            else:
                g.wall(dx0 - 0.40, y_wall0 - 0.90, dx0 - 0.35, y_wall0)
        # a desk 1.4 x 0.7 m against the far wall
        if door_side > 0:
            g.wall(xa + 1.2, y_far - 0.85, xa + 2.6, y_far - 0.15)
        else:
            g.wall(xa + 1.2, y_far + 0.15, xa + 2.6, y_far + 0.85)
    # corner rooms open into their neighbours through a 0.9 m internal door
    for xa in (x_walls[1], x_walls[-2]):
        yd = (y_far + y_wall0) / 2.0
        g.free(xa, yd - 0.45, xa + 0.10, yd + 0.45)


def office_col_y(g, y_walls, x_wall0, x_wall1, x_far, door_side, open_pattern):
    """Offices between horizontal partitions y_walls on the west (-1) or east (+1) side."""
    for i in range(len(y_walls) - 1):
        ya = y_walls[i]
        g.wall(min(x_wall0, x_far), ya, max(x_wall1, x_far), ya + 0.10)
        dy0 = ya + 0.50
        if open_pattern(i):
            g.free(x_wall0, dy0, x_wall1, dy0 + 0.90)
            if door_side > 0:
                g.wall(x_wall1, dy0 - 0.40, x_wall1 + 0.90, dy0 - 0.35)
            else:
                g.wall(x_wall0 - 0.90, dy0 - 0.40, x_wall0, dy0 - 0.35)
        if door_side > 0:
            g.wall(x_far - 0.85, ya + 1.2, x_far - 0.15, ya + 2.6)
        else:
            g.wall(x_far + 0.15, ya + 1.2, x_far + 0.85, ya + 2.6)


def make_fifth_floor():
    g = Grid(40.0, 25.0, UNKNOWN)
    # Building shell and outer wall (0.15 m).
    g.free(0.5, 0.5, 39.5, 24.5)
    g.wall(0.5, 0.5, 39.5, 0.65)
    g.wall(0.5, 24.35, 39.5, 24.5)
    g.wall(0.5, 0.5, 0.65, 24.5)
    g.wall(39.35, 0.5, 39.5, 24.5)

    # Corridor walls on the office side (0.10 m): the outer rectangle of the lap.
    g.wall(4.5, 4.5, 35.5, 4.6)     # south
    g.wall(4.5, 20.4, 35.5, 20.5)   # north
    g.wall(4.5, 4.5, 4.6, 20.5)     # west
    g.wall(35.4, 4.5, 35.5, 20.5)   # east
    # Core walls (0.15 m): the inner rectangle of the lap.
    g.wall(6.4, 6.4, 33.6, 6.55)    # south
    g.wall(6.4, 18.45, 33.6, 18.6)  # north
    g.wall(6.4, 6.4, 6.55, 18.6)    # west
    g.wall(33.45, 6.4, 33.6, 18.6)  # east

    # Offices along the outer side.
    xs = [0.65, 4.5, 8.4, 12.3, 16.2, 20.1, 24.0, 27.9, 31.8, 35.5, 39.35]
    office_row_x(g, xs, 4.5, 4.6, 0.65, -1, lambda i: i % 2 == 1)     # south row
    office_row_x(g, xs, 20.4, 20.5, 24.35, +1, lambda i: i % 2 == 0)  # north row
    ys = [4.5, 8.5, 12.5, 16.5, 20.5]
    office_col_y(g, ys, 4.5, 4.6, 0.65, -1, lambda i: i % 2 == 0)     # west column
    office_col_y(g, ys, 35.4, 35.5, 39.35, +1, lambda i: i % 2 == 1)  # east column
    g.wall(0.65, 20.4, 4.6, 20.5)     # north walls of the west / east columns' top offices
    g.wall(35.4, 20.4, 39.35, 20.5)
    # Bench niche in the south offices' wall (recess 0.5 m deep, bench inside it).
    g.free(26.0, 4.0, 28.0, 4.6)
    g.wall(25.9, 3.9, 26.0, 4.6)
    g.wall(28.0, 3.9, 28.1, 4.6)
    g.wall(25.9, 3.9, 28.1, 4.0)
    g.wall(26.05, 4.0, 27.95, 4.40)  # the bench, 0.4 m deep, flush with the corridor wall

    # --- The core ---------------------------------------------------------------------
    # Laboratory x 6.55..14.55, y 6.55..12.55.
    g.wall(14.55, 6.55, 14.65, 12.65)  # east wall
    g.wall(6.55, 12.55, 14.65, 12.65)  # north wall
    g.free(LAB_DOOR[0], 6.4, LAB_DOOR[1], 6.55)  # the lab's 0.9 m door onto the south corridor
    g.wall(6.55, 7.4, 7.35, 12.55)     # bench along the west wall (0.8 m deep)
    g.wall(7.35, 11.85, 13.75, 12.55)  # bench along the north wall (0.7 m)
    g.wall(13.75, 7.6, 14.55, 11.2)    # bench along the east wall (0.8 m)
    g.wall(12.0, 6.55, 13.6, 7.15)     # short bench on the south wall, clear of the door
    g.wall(8.3, 9.9, 9.1, 10.7)        # an instrument rack standing free in the lab

    # Meeting room x 6.55..14.55, y 12.65..18.45, open door onto the west corridor.
    g.wall(14.55, 12.65, 14.65, 18.45)
    g.free(6.4, 15.0, 6.55, 15.9)
    g.wall(9.0, 14.5, 12.0, 16.5)      # table

    # Stairwell x 14.65..19.5, y 6.55..12.1: blocked.
    g.wall(14.65, 6.55, 19.6, 12.1)

    # Lift lobby: an open alcove x 20.0..23.6 on the south corridor, lifts behind.
    g.wall(19.5, 6.55, 19.6, 12.1)
    g.free(20.0, 6.4, 23.6, 6.55)
    g.wall(19.6, 8.2, 24.1, 12.1)      # three lift shafts (closed doors) and machine room
    g.wall(19.6, 6.55, 20.0, 8.2)      # lobby side walls
    g.wall(23.6, 6.55, 24.1, 8.2)

    # Toilets x 24.1..28.5, y 6.55..12.1: two closed rooms.
    g.wall(24.1, 6.55, 24.2, 12.1)
    g.wall(26.3, 6.55, 26.4, 12.1)
    g.wall(24.1, 12.0, 28.6, 12.1)
    g.wall(28.5, 6.55, 28.6, 12.1)

    # Server room and offices on the east corridor, x 28.6..33.45.
    g.wall(28.6, 12.0, 33.45, 12.1)
    g.wall(28.6, 9.3, 33.45, 9.4)
    g.free(33.45, 10.2, 33.6, 11.1)    # open door (office x 28.6..33.45, y 9.4..12.0)
    g.wall(29.0, 10.0, 29.7, 11.5)     # its desk
    g.wall(28.6, 15.2, 33.45, 15.3)
    g.free(33.45, 13.0, 33.6, 13.9)    # open door (office y 12.1..15.2)
    g.wall(29.0, 13.0, 29.7, 14.4)

    # Offices along the north corridor, x 14.65..28.6, y 12.1..18.45.
    for xa in (19.5, 24.1, 28.5):
        g.wall(xa, 12.1, xa + 0.10, 18.45)
    g.wall(14.65, 12.0, 19.5, 12.1)
    g.free(15.5, 18.45, 16.4, 18.6)    # open door
    g.wall(15.2, 13.0, 17.0, 13.7)
    g.free(24.9, 18.45, 25.8, 18.6)    # open door
    g.wall(25.0, 13.0, 26.8, 13.7)
    g.wall(30.0, 15.3, 30.1, 18.45)    # two small offices, closed

    # Furniture in the corridors.
    g.wall(35.0, 10.0, 35.4, 11.2)     # filing cabinet, east corridor (1.4 m passage)
    g.wall(15.0, 20.0, 17.0, 20.4)     # bench, north corridor (1.4 m passage)
    return g


FIFTH_FLOOR_MISSION = [
    (10.5, 9.0, "start: inside the lab, facing its door"),
    (10.5, 7.2, "just inside the lab door"),
    (10.5, 5.5, "just out of the door, south corridor centre line"),
    (20.0, 5.5, "south corridor, past the lift lobby"),
    (34.5, 5.5, "south-east corner"),
    (34.5, 12.5, "east corridor, past the filing cabinet"),
    (34.5, 19.5, "north-east corner"),
    (20.0, 19.5, "north corridor, past the bench"),
    (5.5, 19.5, "north-west corner"),
    (5.5, 12.5, "west corridor"),
    (5.5, 5.5, "south-west corner"),
    (10.5, 5.5, "back at the lab door"),
    (10.5, 7.2, "just inside the lab door"),
    (10.5, 9.5, "goal: inside the lab"),
]


# --------------------------------------------------------------------------- corridor test

def make_corridor_test():
    """20 x 4 m: a closed straight corridor 1.8 m wide, x 0.65..19.35, y 1.1..2.9."""
    g = Grid(20.0, 4.0, UNKNOWN)
    g.free(0.5, 0.95, 19.5, 3.05)
    g.wall(0.5, 0.95, 19.5, 1.1)
    g.wall(0.5, 2.9, 19.5, 3.05)
    g.wall(0.5, 0.95, 0.65, 3.05)
    g.wall(19.35, 0.95, 19.5, 3.05)
    return g


CORRIDOR_MISSION = [
    (1.5, 2.0, "start, west end, corridor centre line"),
    (18.5, 2.0, "goal, east end"),
]


# --------------------------------------------------------------------------- check

def check(g, waypoints, name):
    """Configuration-space check (see the module docstring). Returns a list of error strings."""
    w, h, px = g.w, g.h, g.px
    r_inf = INFLATION / RES + 0.5  # centre-to-centre distance needed (ConfigSpace's rule)
    r_wp = WAYPOINT_CLEARANCE / RES
    rad = int(r_wp) + 1
    offs_inf = [(dc, dr) for dr in range(-rad, rad + 1) for dc in range(-rad, rad + 1)
                if dc * dc + dr * dr < r_inf * r_inf]
    blocked = bytearray(w * h)
    for r in range(h):
        for c in range(w):
            if px[r * w + c] != FREE:
                blocked[r * w + c] = 1
    # Inflate: stamp a disc around every non-free pixel bordering a free one.
    cspace = bytearray(blocked)
    for r in range(h):
        for c in range(w):
            if not blocked[r * w + c]:
                continue
            edge = False
            for dc, dr in ((1, 0), (-1, 0), (0, 1), (0, -1)):
                cc, rr = c + dc, r + dr
                if 0 <= cc < w and 0 <= rr < h and not blocked[rr * w + cc]:
                    edge = True
                    break
            if not edge:
                continue
            for dc, dr in offs_inf:
                cc, rr = c + dc, r + dr
                if 0 <= cc < w and 0 <= rr < h:
                    cspace[rr * w + cc] = 1
    errors = []
    cells = []
    for i, (x, y, _) in enumerate(waypoints):
        c, r = int(x / RES), h - 1 - int(y / RES)
        cells.append((c, r))
        nearest = None
        for dr in range(-rad, rad + 1):
            for dc in range(-rad, rad + 1):
                cc, rr = c + dc, r + dr
                if not (0 <= cc < w and 0 <= rr < h) or blocked[rr * w + cc]:
                    d = ((dc * dc + dr * dr) ** 0.5 - 0.5) * RES
                    nearest = d if nearest is None else min(nearest, d)
        if nearest is not None and nearest < WAYPOINT_CLEARANCE:
            errors.append("%s: waypoint %d (%g, %g) is %.2f m from a wall (< %.2f)"
                          % (name, i + 1, x, y, nearest, WAYPOINT_CLEARANCE))
        if cspace[r * w + c]:
            errors.append("%s: waypoint %d (%g, %g) is not free in configuration space"
                          % (name, i + 1, x, y))
    # Flood fill from the first waypoint over whole free 10 x 10 px blocks.
    m = MIN_CELL_PX
    bw, bh = w // m, h // m
    bfree = bytearray(bw * bh)
    for br in range(bh):
        for bc in range(bw):
            bfree[br * bw + bc] = all(
                not cspace[(br * m + i) * w + bc * m + j] for i in range(m) for j in range(m))
    blocks = [(c // m, r // m) for c, r in cells]
    seen = bytearray(bw * bh)
    b0 = blocks[0]
    q = deque([b0])
    seen[b0[1] * bw + b0[0]] = 1
    n_free = 0
    while q:
        c, r = q.popleft()
        n_free += 1
        for dc, dr in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            cc, rr = c + dc, r + dr
            if 0 <= cc < bw and 0 <= rr < bh and not seen[rr * bw + cc] and bfree[rr * bw + cc]:
                seen[rr * bw + cc] = 1
                q.append((cc, rr))
    for i, (c, r) in enumerate(blocks):
        if not seen[r * bw + c]:
            errors.append("%s: waypoint %d's %d px block is not connected to waypoint 1's"
                          % (name, i + 1, m))
    print("%s: %d x %d px, %d free %d px blocks reachable from the start"
          % (name, w, h, n_free, m), file=sys.stderr)
    return errors


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.join(here, "..", "maps"), help="output folder")
    ap.add_argument("--png", action="store_true", help="also write PNG previews")
    ap.add_argument("--check", action="store_true", help="verify waypoints and connectivity")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)

    maps = [
        ("fifth_floor", make_fifth_floor(), FIFTH_FLOOR_MISSION,
         "The p3dx fifth floor: 40 x 25 m, lab, lap of four corridors, offices."),
        ("corridor_test", make_corridor_test(), CORRIDOR_MISSION,
         "A 20 x 4 m map with one straight 1.8 m corridor, for tests."),
    ]
    errors = []
    for name, g, mission, comment in maps:
        g.write_pgm(os.path.join(args.out, name + ".pgm"))
        write_yaml(os.path.join(args.out, name + ".yaml"), name + ".pgm", comment)
        header = ("# Mission waypoints for %s.yaml: `x y` in metres (world frame), in order.\n"
                  "# Generated by scripts/make_fifth_floor.py.\n" % name)
        write_mission(os.path.join(args.out, name + "_mission.txt"), header, mission)
        if args.png:
            g.write_png(os.path.join(args.out, name + ".png"))
        if args.check:
            errors += check(g, mission, name)
    for e in errors:
        print(e, file=sys.stderr)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
