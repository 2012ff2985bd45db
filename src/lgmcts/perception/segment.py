"""Object segmentation on a top view of the table: instance masks when given, else plateaus.

Every pixel is back-projected and measured against the table plane. Pixels higher than
``MIN_OBJECT_HEIGHT_M`` above the table, inside the workspace, are object pixels; they are
splatted into a top-view grid of ``CELL_M`` cells over the workspace, keeping per cell the
highest point (a z-buffer seen from above) and its colour in CIELAB.

Without masks, objects are the *plateaus* of that height map: all our shapes are flat-topped
extrusions, so an object seen from above is a region of constant height, and neighbouring
objects (touching ones, or one stacked on another) differ in height (a step of more than
``HEIGHT_STEP_M``) or in colour (a CIELAB distance over ``COLOR_EDGE_DE``). OpenCV labels the
connected cells that have no such edge to a neighbour, and the cells along edges go to the
neighbouring plateau of the closest height (and a near colour: ``GROW_COLOR_DE``). Cores too small
for a plateau (the narrow top of a 3-high tower, whose edge cells eat most of it) seed plateaus
of their own when no plateau of their height took them; what is still left forms plateaus of one
height and colour (``_height_components``), and specks join the neighbour of the closest height.
Plateaus smaller than ``MIN_SEGMENT_CELLS`` are segments only when they top everything around
them (a tower's top, from ``MIN_TOWER_TOP_CELLS``), stand free on the table (a small object on its own: cells are a physical
grid, so a far object keeps its cell count while its pixels fall), or are flat pieces at the
foot of a higher plateau (a support's 4 mm rim around what rests on it; perception keeps them
only when they fit as that support).
Fragments of one partly covered object (the
visible rim of a plate under a bowl cut in pieces) are merged when they share height and
colour and touch the same higher plateau; neighbouring pieces of nearly the same height and
colour (one surface cut by noisy edge cells) are merged too.

With masks (an instance image from any 2-D detector or segmenter, 0 = background), the
object pixels are grouped by mask id instead.

A :class:`Segment` carries the image pixels of one object and its top height; fitting is in
:mod:`lgmcts.perception.fit`.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from lgmcts.scene.model import Workspace

MIN_OBJECT_HEIGHT_M = 0.006  # lower readings belong to the table (noise is about 1.5 mm)
CELL_M = 0.0025  # top-view grid cell
HEIGHT_STEP_M = 0.006  # a larger step between neighbouring cells separates two objects
COLOR_EDGE_DE = 14.0  # CIELAB distance (L weighted by 0.5) separating two objects' colours
MIN_SEGMENT_CELLS = 24  # smaller plateaus are noise (1.5 cm^2)
MIN_TOP_PLATEAU_CELLS = 10  # a tower's top plateau may be this small (6 cm^2)
MIN_TOP_CORE_CELLS = 6  # a smaller core of cells off every height and colour edge is noise
MIN_TOWER_TOP_CELLS = 6  # a plateau topping all around it may be this small (a 6 mm square on a tower, far)
WORKSPACE_MARGIN_M = 0.01
L_WEIGHT = 0.5  # shading changes lightness more than hue
GROW_COLOR_DE = 2 * COLOR_EDGE_DE  # edge cells join a neighbouring plateau only of a colour this close


@dataclass(frozen=True)
class Segment:
    """One object's evidence.

    Attributes:
        id: the mask id (given masks) or the plateau number (1, 2, ...).
        pixels: (N,) flat indices into the image of the pixels that belong to the object.
        cells: (M, 2) top-view cells (row, col) where this object is the highest surface.
        top_m: height (m) of the object's top above the table (median of its top cells).
        rim_only: a small plateau whose only evidence of an object is lying at the foot of a
            higher one (:func:`_rim_pieces`): it is kept only as the rim of that one's support.
    """

    id: int
    pixels: np.ndarray
    cells: np.ndarray
    top_m: float
    rim_only: bool = False


@dataclass(frozen=True)
class TopView:
    """The z-buffer of the object pixels seen from above.

    Attributes:
        height: (ny, nx) float32 m, 0 where there is no object reading.
        lab: (ny, nx, 3) float32 CIELAB of the highest point of each cell.
        pixel: (ny, nx) int64 flat image index of that point, -1 where empty.
        x0, y0: world coordinates of the grid's corner (cell (0, 0) spans [x0, x0 + CELL_M)).
    """

    height: np.ndarray
    lab: np.ndarray
    pixel: np.ndarray
    x0: float
    y0: float

    def cell_of(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(row, col) of world points (N, 2); may fall outside the grid."""
        col = np.floor((xy[:, 0] - self.x0) / CELL_M).astype(np.int64)
        row = np.floor((xy[:, 1] - self.y0) / CELL_M).astype(np.int64)
        return row, col

    def cell_centres(self, cells: np.ndarray) -> np.ndarray:
        return np.c_[self.x0 + (cells[:, 1] + 0.5) * CELL_M, self.y0 + (cells[:, 0] + 0.5) * CELL_M]


def lab_image(rgb: np.ndarray) -> np.ndarray:
    """CIELAB (L 0..100) of an RGB uint8 image, float32."""
    return cv2.cvtColor(rgb.astype(np.float32) / 255.0, cv2.COLOR_RGB2Lab)


def object_pixels(points: np.ndarray, heights: np.ndarray, workspace: Workspace) -> np.ndarray:
    """Boolean (h, w): pixels above the table inside the workspace (with a small margin)."""
    m = WORKSPACE_MARGIN_M
    x, y = points[..., 0], points[..., 1]
    with np.errstate(invalid="ignore"):
        return ((heights > MIN_OBJECT_HEIGHT_M) & (x >= workspace.x[0] - m) & (x <= workspace.x[1] + m)
                & (y >= workspace.y[0] - m) & (y <= workspace.y[1] + m))


def top_view(points: np.ndarray, heights: np.ndarray, lab: np.ndarray, mask: np.ndarray,
             workspace: Workspace) -> TopView:
    """Splat the masked pixels into the top-view grid, keeping the highest per cell."""
    m = WORKSPACE_MARGIN_M
    x0, y0 = workspace.x[0] - m, workspace.y[0] - m
    nx = int(np.ceil((workspace.width_x + 2 * m) / CELL_M))
    ny = int(np.ceil((workspace.width_y + 2 * m) / CELL_M))
    idx = np.flatnonzero(mask.ravel())
    pts = points.reshape(-1, 3)[idx]
    h = heights.ravel()[idx]
    col = np.clip(np.floor((pts[:, 0] - x0) / CELL_M).astype(np.int64), 0, nx - 1)
    row = np.clip(np.floor((pts[:, 1] - y0) / CELL_M).astype(np.int64), 0, ny - 1)
    order = np.argsort(-h, kind="stable")
    flat = row[order] * nx + col[order]
    uniq, first = np.unique(flat, return_index=True)  # first occurrence = highest point of the cell
    height = np.zeros(ny * nx, np.float32)
    pixel = np.full(ny * nx, -1, np.int64)
    height[uniq] = h[order][first]
    pixel[uniq] = idx[order][first]
    labf = np.zeros((ny * nx, 3), np.float32)
    labf[uniq] = lab.reshape(-1, 3)[pixel[uniq]]
    return TopView(height.reshape(ny, nx), labf.reshape(ny, nx, 3), pixel.reshape(ny, nx), x0, y0)


MAX_HOLE_CELLS = 6  # enclosed empty pieces up to this size are holes in a surface, not gaps


def _fill_holes(tv: TopView) -> tuple[np.ndarray, np.ndarray]:
    """Height and Lab with small enclosed empty pieces inside objects filled from their
    neighbours (far from the camera the grid is finer than the pixels). Gaps between two
    objects reach the open table, so they stay empty, however narrow."""
    occ = (tv.height > 0).astype(np.uint8)
    n, lab_empty, stats, _ = cv2.connectedComponentsWithStats(1 - occ, connectivity=4)
    small = np.zeros(n, bool)
    small[1:] = stats[1:, cv2.CC_STAT_AREA] <= MAX_HOLE_CELLS
    small[0] = False
    hole = small[lab_empty] & (occ == 0)
    height, lab = tv.height.copy(), tv.lab.copy()
    for _ in range(3):  # a hole of up to 6 cells fills in a few rounds from its rim
        if not hole.any():
            break
        dil = cv2.dilate(height, np.ones((3, 3), np.uint8))
        fill = hole & (dil > 0)
        height[fill] = dil[fill]
        for c in range(3):  # colour of the highest occupied neighbour
            lab_c = np.where(height > 0, lab[..., c], -1e3).astype(np.float32)
            lab[..., c][fill] = cv2.dilate(lab_c, np.ones((3, 3), np.uint8))[fill]
        hole &= ~fill
    return height, lab


def colour_distance(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """CIELAB distance of ``a`` and ``b`` (..., 3), lightness weighted by ``L_WEIGHT``."""
    d = a - b
    return np.sqrt((L_WEIGHT * d[..., 0]) ** 2 + d[..., 1] ** 2 + d[..., 2] ** 2)


def plateaus(tv: TopView) -> np.ndarray:
    """Label image (ny, nx) int32 of the plateaus (0: no object)."""
    height, lab = _fill_holes(tv)
    occ = height > 0
    # one noisy cell does not make an edge; empty cells take a neighbour's height so that the
    # median at an object's border does not sink towards the table
    padded = np.where(occ, height, cv2.dilate(height, np.ones((3, 3), np.uint8))).astype(np.float32)
    hs = np.where(occ, cv2.medianBlur(padded, 3), 0).astype(np.float32)
    edge = np.zeros(occ.shape, bool)
    for dr, dc in ((0, 1), (1, 0), (1, 1), (1, -1)):
        a = (slice(None, -dr or None) if dr else slice(None), slice(None, -dc) if dc > 0 else slice(-dc or None, None))
        b = (slice(dr, None) if dr else slice(None), slice(dc, None) if dc > 0 else slice(None, dc or None))
        both = occ[a] & occ[b]
        cut = both & ((np.abs(hs[a] - hs[b]) > HEIGHT_STEP_M) | (colour_distance(lab[a], lab[b]) > COLOR_EDGE_DE))
        edge[a] |= cut
        edge[b] |= cut
    core = occ & ~edge
    n, labels = cv2.connectedComponents(core.astype(np.uint8), connectivity=4)
    labels = labels.astype(np.int32)
    sizes = np.bincount(labels.ravel(), minlength=n)
    labels[sizes[labels] < MIN_SEGMENT_CELLS] = 0  # slivers (a star's tip cut off by edge cells) rejoin below
    by_colour = _neighbour_steps(hs, lab)
    labels = _grow(labels, occ, by_colour)
    # small cores left over with no plateau of their height next to them: the narrow top of a
    # tower (its edge cells eat most of it) or an upper step of one; they seed plateaus of their own
    rest = occ & (labels == 0)
    if rest.any():
        n_small, small = cv2.connectedComponents((core & rest).astype(np.uint8), connectivity=4)
        sizes = np.bincount(small.ravel(), minlength=n_small)
        keep = (small > 0) & (sizes[small] >= MIN_TOP_CORE_CELLS)
        if keep.any():
            labels[keep] = small[keep] + labels.max()
            labels = _grow(labels, occ, by_colour)
    # what is left: pieces of one height and colour (a thin object with no core, far away) are
    # plateaus; specks (edge cells of blended colour) join the neighbour of the closest height
    rest = occ & (labels == 0)
    if rest.any():
        extra = _height_components(rest, hs, lab)
        sizes = np.bincount(extra.ravel())
        keep = (extra > 0) & (sizes[extra] >= MIN_TOP_CORE_CELLS)
        labels[keep] = extra[keep] + labels.max()
        labels = _grow(labels, occ, _neighbour_steps(hs, None))
    rest = occ & (labels == 0)  # small pieces with no plateau of their height nearby
    if rest.any():  # (a square's corners around the disc on top of it) stay, for merge_fragments
        extra = _height_components(rest, hs, None)
        labels[extra > 0] = extra[extra > 0] + labels.max()
    return labels


def _neighbour_steps(hs: np.ndarray, lab: np.ndarray | None) -> list[tuple[int, int, np.ndarray]]:
    """Per neighbour direction ``(dr, dc)``: the height difference (m) of each cell to that
    neighbour where a plateau may grow across it (within ``HEIGHT_STEP_M``, and a colour within
    ``GROW_COLOR_DE`` unless ``lab`` is None), else inf. Computed once for all rounds of growth."""
    out = []
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            if dr == 0 and dc == 0:
                continue
            d = np.abs(np.roll(np.roll(hs, dr, 0), dc, 1) - hs)
            ok = d <= HEIGHT_STEP_M
            if lab is not None:
                ok &= colour_distance(np.roll(np.roll(lab, dr, 0), dc, 1), lab) <= GROW_COLOR_DE
            out.append((dr, dc, np.where(ok, d, np.inf).astype(np.float32)))
    return out


def _grow(labels: np.ndarray, occ: np.ndarray, steps: list[tuple[int, int, np.ndarray]]) -> np.ndarray:
    """Unlabelled occupied cells join the neighbouring plateau of the closest height, across the
    ``steps`` of :func:`_neighbour_steps` (within ``HEIGHT_STEP_M``, and with colour, a colour
    within ``GROW_COLOR_DE`` of the neighbour's), in rounds of growth: an object with no plateau
    of its own (thin, far, noisy) is not taken over by a touching one of another colour."""
    labels = labels.copy()
    for _ in range(16):
        todo = occ & (labels == 0)
        if not todo.any():
            break
        best = np.full(occ.shape, np.inf, np.float32)
        pick = np.zeros(occ.shape, np.int32)
        for dr, dc, d_step in steps:
            lab_n = np.roll(np.roll(labels, dr, 0), dc, 1)
            d = np.where(lab_n > 0, d_step, np.inf)
            better = todo & (d < best)
            best[better] = d[better]
            pick[better] = lab_n[better]
        if not pick[todo].any():
            break
        labels[todo] = pick[todo]
    return labels


def _height_components(mask: np.ndarray, hs: np.ndarray, lab: np.ndarray | None) -> np.ndarray:
    """Connected components (8-neighbours) of the ``mask`` cells, neighbours joined only when
    their heights differ by at most ``HEIGHT_STEP_M`` and their colours by at most
    ``GROW_COLOR_DE`` (scipy's graph components): the visible rim of a ring under a hexagon
    and the base square's top beside it stay apart. ``lab`` None: any colour."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    ny, nx = mask.shape
    index = np.full(mask.shape, -1, np.int64)
    cells = np.flatnonzero(mask.ravel())
    index.ravel()[cells] = np.arange(len(cells))
    src, dst = [], []
    for dr, dc in ((0, 1), (1, 0), (1, 1), (1, -1)):
        a = (slice(0, ny - dr), slice(max(0, -dc), nx - max(0, dc)))
        b = (slice(dr, ny), slice(max(0, dc), nx + min(0, dc)))
        ok = mask[a] & mask[b] & (np.abs(hs[a] - hs[b]) <= HEIGHT_STEP_M)
        if lab is not None:
            ok &= colour_distance(lab[a], lab[b]) <= GROW_COLOR_DE
        src.append(index[a][ok])
        dst.append(index[b][ok])
    src, dst = np.concatenate(src), np.concatenate(dst)
    graph = coo_matrix((np.ones(len(src), np.int8), (src, dst)), shape=(len(cells), len(cells)))
    _, comp = connected_components(graph, directed=False)
    out = np.zeros(mask.shape, np.int32)
    out.ravel()[cells] = comp + 1
    return out


def merge_fragments(labels: np.ndarray, tv: TopView) -> np.ndarray:
    """Merge plateaus of one partly covered object: same height and colour, both touching the
    same higher plateau."""
    ids = [int(i) for i in np.unique(labels) if i > 0]
    if len(ids) < 2:
        return labels
    top = {i: float(np.median(tv.height[labels == i])) for i in ids}
    col = {}
    for i in ids:
        sel = (labels == i) & (tv.pixel >= 0)
        col[i] = np.median(tv.lab[sel], axis=0) if sel.any() else np.zeros(3, np.float32)
    kernel = np.ones((3, 3), np.uint8)
    touches: dict[int, set] = {}
    neighbours: dict[int, set] = {}
    for i in ids:
        ring = (cv2.dilate((labels == i).astype(np.uint8), kernel, iterations=2) > 0) & (labels != i) & (labels > 0)
        near = {int(j) for j in np.unique(labels[ring])}
        touches[i] = {j for j in near if top[j] > top[i] + HEIGHT_STEP_M}
        neighbours[i] = near
    parent = {i: i for i in ids}

    def find(i):
        while parent[i] != i:
            i = parent[i]
        return i

    for a in ids:
        for b in ids:
            if a >= b:
                continue
            dh, de = abs(top[a] - top[b]), float(colour_distance(col[a], col[b]))
            # pieces of one surface cut apart by noisy edge cells, or around the same object on top
            if (b in neighbours[a] and dh < HEIGHT_STEP_M / 2 and de < COLOR_EDGE_DE / 2) or \
                    (touches[a] & touches[b] and dh < HEIGHT_STEP_M and de < COLOR_EDGE_DE):
                parent[find(b)] = find(a)
    out = labels.copy()
    for i in ids:
        out[labels == i] = find(i)
    return out


def segments_from_plateaus(labels: np.ndarray, tv: TopView, points: np.ndarray, mask: np.ndarray,
                           unseen: np.ndarray | None = None) -> list[Segment]:
    """One :class:`Segment` per plateau of at least ``MIN_SEGMENT_CELLS`` cells, numbered 1, 2, ...
    (smaller ones: a tower's top, or one standing free on the table, where ``unseen``, (ny, nx)
    bool of cells with no reading, is not table seen).

    An object pixel belongs to the plateau of its cell; side-wall pixels project onto their own
    object's outline, so they go with it."""
    ny, nx = labels.shape
    idx = np.flatnonzero(mask.ravel())
    pts = points.reshape(-1, 3)[idx]
    row, col = tv.cell_of(pts[:, :2])
    inside = (row >= 0) & (row < ny) & (col >= 0) & (col < nx)
    lab_px = np.zeros(len(idx), np.int32)
    lab_px[inside] = labels[row[inside], col[inside]]
    out = []
    tops = _tower_tops(labels, tv) | _free_standing(labels, unseen)
    rims = _rim_pieces(labels, tv) - tops
    for i in [i for i in np.unique(labels) if i > 0]:
        cells = np.argwhere(labels == i)
        if len(cells) < (MIN_TOWER_TOP_CELLS if i in tops else MIN_TOP_PLATEAU_CELLS if i in rims
                         else MIN_SEGMENT_CELLS):
            continue
        out.append(Segment(id=len(out) + 1, pixels=idx[lab_px == i], cells=cells,
                           top_m=float(np.median(tv.height[labels == i])),
                           rim_only=bool(i in rims and len(cells) < MIN_SEGMENT_CELLS)))
    return out


def _small_plateau_rings(labels: np.ndarray, sizes: np.ndarray, min_cells: int = MIN_TOP_PLATEAU_CELLS):
    """(label, window, ring) of each plateau of ``min_cells`` to ``MIN_SEGMENT_CELLS`` cells:
    ``ring`` marks the cells up to two out from it within the window ``labels[window]``."""
    kernel = np.ones((3, 3), np.uint8)
    for i in np.flatnonzero((sizes >= min_cells) & (sizes < MIN_SEGMENT_CELLS)):
        if i == 0:
            continue
        mine = (labels == i).astype(np.uint8)
        x, y, w, h = cv2.boundingRect(mine)
        sl = (slice(max(0, y - 3), y + h + 3), slice(max(0, x - 3), x + w + 3))
        m = mine[sl]
        yield int(i), sl, (cv2.dilate(m, kernel, iterations=2) > 0) & (m == 0)


def _tower_tops(labels: np.ndarray, tv: TopView) -> set[int]:
    """Plateaus of ``MIN_TOWER_TOP_CELLS`` to ``MIN_SEGMENT_CELLS`` cells higher than every
    plateau around them by more than ``HEIGHT_STEP_M``, one of which they stand in: the small top
    of a tower (a 10 mm square, 16 cells; a 6 mm one far from the camera, 9), not noise (noise is
    not a flat patch above its surroundings: a reading blended between two surfaces lies below
    the higher one)."""
    sizes = np.bincount(labels.ravel())
    out = set()
    for i, sl, ring in _small_plateau_rings(labels, sizes, MIN_TOWER_TOP_CELLS):
        around = labels[sl][ring]
        around = around[around > 0]
        if len(around) < ring.sum() / 2:  # mostly empty around: not standing in anything
            continue
        top = float(np.median(tv.height[labels == i]))
        if all(top > float(np.median(tv.height[labels == j])) + HEIGHT_STEP_M for j in np.unique(around)
               if sizes[j] >= MIN_TOP_CORE_CELLS):  # (specks of blended edge heights aside)
            out.add(int(i))
    return out


FREE_MAX_AROUND = 0.2  # of the cells around a small plateau that hold another object: at most this, it stands free


def _free_standing(labels: np.ndarray, unseen: np.ndarray | None = None) -> set[int]:
    """Plateaus of ``MIN_TOP_PLATEAU_CELLS`` to ``MIN_SEGMENT_CELLS`` cells with the table
    seen around them (at most ``FREE_MAX_AROUND`` of the cells two cells out hold another
    plateau or, in ``unseen``, no reading at all): a small object on its own (a 12 mm disc,
    113 mm^2, 18 cells, whatever its distance from the camera), not noise (the table's noise is a
    quarter of ``MIN_OBJECT_HEIGHT_M``, and the specks of blended heights at an object's edge lie
    against that object), nor a piece of a larger object the rest of which the camera does not see."""
    out = set()
    for i, sl, ring in _small_plateau_rings(labels, np.bincount(labels.ravel())):
        taken = labels[sl][ring] > 0
        if unseen is not None:
            taken |= unseen[sl][ring]
        if np.count_nonzero(taken) <= FREE_MAX_AROUND * np.count_nonzero(ring):
            out.add(int(i))
    return out


RIM_MIN_HIGHER = 0.15  # of the cells around a small plateau in a higher one: it may be a support's rim
RIM_MAX_SPREAD_M = 0.005  # ... if flat (interquartile range of its heights; wall bands spread by centimetres)


def _rim_pieces(labels: np.ndarray, tv: TopView) -> set[int]:
    """Plateaus of ``MIN_TOP_PLATEAU_CELLS`` to ``MIN_SEGMENT_CELLS`` cells, flat (within
    ``RIM_MAX_SPREAD_M``), with at least ``RIM_MIN_HIGHER`` of the cells two cells out in a
    plateau higher by more than ``HEIGHT_STEP_M``: pieces of the 4 mm rim that a support shows
    around what rests on it (a 31 mm ring under a 23 mm hexagon). Perception keeps one only when
    it fits as that support's rim (:func:`lgmcts.perception.stacks.rim_of`)."""
    sizes = np.bincount(labels.ravel())
    small = [i for i in np.flatnonzero((sizes >= MIN_TOP_PLATEAU_CELLS) & (sizes < MIN_SEGMENT_CELLS)) if i > 0]
    out = set()
    kernel = np.ones((3, 3), np.uint8)
    for i in small:
        mine = (labels == i).astype(np.uint8)
        h_i = tv.height[mine > 0]
        q25, q50, q75 = np.percentile(h_i, [25, 50, 75])
        if q75 - q25 > RIM_MAX_SPREAD_M:
            continue
        x, y, w, h = cv2.boundingRect(mine)
        sl = (slice(max(0, y - 3), y + h + 3), slice(max(0, x - 3), x + w + 3))
        m = mine[sl]
        ring = (cv2.dilate(m, kernel, iterations=2) > 0) & (m == 0)
        around = labels[sl][ring]
        higher = [j for j in np.unique(around) if j > 0 and j != i and sizes[j] >= MIN_TOP_CORE_CELLS
                  and float(np.median(tv.height[labels == j])) > q50 + HEIGHT_STEP_M]
        if higher and np.count_nonzero(np.isin(around, higher)) >= RIM_MIN_HIGHER * np.count_nonzero(ring):
            out.add(int(i))
    return out


def segments_from_masks(masks: np.ndarray, tv: TopView, mask: np.ndarray) -> tuple[list[Segment], list[int]]:
    """Segments grouped by the given instance ids; also the ids with no object pixels."""
    flat_masks = masks.ravel()
    out, empty = [], []
    top_owner = np.where(tv.pixel >= 0, flat_masks[np.maximum(tv.pixel, 0)], 0)
    for mid in [int(i) for i in np.unique(flat_masks) if i > 0]:
        px = np.flatnonzero((flat_masks == mid) & mask.ravel())
        cells = np.argwhere(top_owner == mid)
        if len(px) == 0 or len(cells) == 0:
            empty.append(mid)
            continue
        out.append(Segment(id=mid, pixels=px, cells=cells, top_m=float(np.median(tv.height[top_owner == mid]))))
    return out, empty


HOLE_PROBE_M = 0.004  # a ring's hole (6 mm radius) is probed this far around the fitted centre
HOLE_MIN_EMPTY = 0.6  # of the probed cells the camera can see: lower than the top or without reading
HOLE_MIN_SEEN = 0.5  # of the probed cells: fewer are not covered by a higher object -> cannot tell


def centre_hole(tv: TopView, x_m: float, y_m: float, top_m: float) -> bool | None:
    """Does a flat top at height ``top_m`` have a hole around ``(x_m, y_m)`` (world, m)?

    The probed cells (within ``HOLE_PROBE_M``) that hold a higher object cannot be seen; of
    the others, a hole shows as cells lower than the top by more than ``HEIGHT_STEP_M`` or with
    no reading (the table at the bottom of the hole is hidden by its wall from an oblique view).
    Single cells without reading far from the camera (the grid is finer than the pixels there)
    are too few to make a hole. None when too little of the centre is visible to tell."""
    ny, nx = tv.height.shape
    r = int(np.ceil(HOLE_PROBE_M / CELL_M))
    row0, col0 = int(np.floor((y_m - tv.y0) / CELL_M)), int(np.floor((x_m - tv.x0) / CELL_M))
    rows, cols = np.mgrid[row0 - r:row0 + r + 1, col0 - r:col0 + r + 1]
    centres = np.c_[tv.x0 + (cols.ravel() + 0.5) * CELL_M, tv.y0 + (rows.ravel() + 0.5) * CELL_M]
    near = np.hypot(centres[:, 0] - x_m, centres[:, 1] - y_m) <= HOLE_PROBE_M
    rows, cols = rows.ravel()[near], cols.ravel()[near]
    inside = (rows >= 0) & (rows < ny) & (cols >= 0) & (cols < nx)
    if not inside.all():
        return None
    h = tv.height[rows, cols]
    seen = h <= top_m + HEIGHT_STEP_M
    if seen.sum() < HOLE_MIN_SEEN * len(h):
        return None
    return bool(np.mean(h[seen] < top_m - HEIGHT_STEP_M) >= HOLE_MIN_EMPTY)


MAX_SPLIT_EROSIONS = 3  # cells: two objects touching along up to ~15 mm come apart
MIN_PART_CELLS = 12


def split_segment(seg: Segment, tv: TopView, flat_points: np.ndarray, first_id: int) -> list[Segment] | None:
    """Two or more objects of one height and colour that touch form one plateau: split it where
    it is narrowest (erode until it falls apart, then grow the pieces back inside it). None when
    it does not fall apart. The caller keeps the split only if every piece fits a shape well."""
    r0, c0 = seg.cells.min(axis=0)
    shape = seg.cells.max(axis=0) - (r0, c0) + 3
    mask = np.zeros(tuple(shape), np.uint8)
    mask[seg.cells[:, 0] - r0 + 1, seg.cells[:, 1] - c0 + 1] = 1
    kernel = np.ones((3, 3), np.uint8)
    for k in range(1, MAX_SPLIT_EROSIONS + 1):
        n, lab = cv2.connectedComponents(cv2.erode(mask, kernel, iterations=k), connectivity=8)
        sizes = np.bincount(lab.ravel(), minlength=n)
        big = [i for i in range(1, n) if sizes[i] >= MIN_PART_CELLS]
        if len(big) >= 2:
            break
    else:
        return None
    markers = np.where(np.isin(lab, big), lab, 0).astype(np.float32)
    for _ in range(k + 2):  # grow back inside the plateau
        grown = cv2.dilate(markers, kernel)
        markers = np.where((markers == 0) & (mask > 0), grown, markers)
    rows, cols = tv.cell_of(flat_points[seg.pixels, :2])
    rr, cc = rows - r0 + 1, cols - c0 + 1
    ok = (rr >= 0) & (rr < shape[0]) & (cc >= 0) & (cc < shape[1])
    part_of_px = np.zeros(len(seg.pixels), np.int64)
    part_of_px[ok] = markers[rr[ok], cc[ok]].astype(np.int64)
    out = []
    for n_part, i in enumerate(big):
        cells = np.argwhere(markers == i) + (r0 - 1, c0 - 1)
        px = seg.pixels[part_of_px == i]
        if len(px) == 0:
            return None
        out.append(Segment(id=first_id + n_part, pixels=px, cells=cells,
                           top_m=float(np.median(tv.height[cells[:, 0], cells[:, 1]]))))
    return out


MAX_SHADOW_GAP_CELLS = 48  # pieces of one object apart by up to 120 mm of unseen cells (behind a can)


def shadow_split_pairs(segs: list[Segment], tv: TopView, unseen: np.ndarray) -> list[tuple[int, int]]:
    """Pairs of segment ids that may be one object cut in two by the shadow of a taller one in
    front of it (a fork behind a can): nearly the same top height (within ``HEIGHT_STEP_M / 2``)
    and colour (closer than an object edge, ``COLOR_EDGE_DE``: a far knife's pieces either side of a can
    differ by 9.5 in its light), the gap between them made only of ``unseen``
    cells ((ny, nx) bool: no reading of any surface, table included), at most
    ``MAX_SHADOW_GAP_CELLS`` wide. The caller keeps a merge only if the pieces fit one shape well."""
    if len(segs) < 2 or not unseen.any():
        return []
    col = {}
    for s in segs:
        c = tv.lab[s.cells[:, 0], s.cells[:, 1]]
        col[s.id] = np.median(c, axis=0)
    kernel = np.ones((3, 3), np.uint8)
    ny, nx = tv.height.shape
    out = []
    for a_i, a in enumerate(segs):
        for b in segs[a_i + 1:]:
            if abs(a.top_m - b.top_m) >= HEIGHT_STEP_M / 2 or colour_distance(col[a.id], col[b.id]) >= COLOR_EDGE_DE:
                continue
            a_lo, a_hi, b_lo, b_hi = a.cells.min(axis=0), a.cells.max(axis=0), b.cells.min(axis=0), b.cells.max(axis=0)
            if np.any(np.maximum(a_lo, b_lo) - np.minimum(a_hi, b_hi) > MAX_SHADOW_GAP_CELLS):  # boxes too far apart
                continue
            lo, hi = np.minimum(a_lo, b_lo), np.maximum(a_hi, b_hi)
            r0, c0 = max(0, lo[0] - 1), max(0, lo[1] - 1)
            r1, c1 = min(ny, hi[0] + 2), min(nx, hi[1] + 2)
            free = unseen[r0:r1, c0:c1].astype(np.uint8)
            front = np.zeros_like(free)
            front[a.cells[:, 0] - r0, a.cells[:, 1] - c0] = 1
            target = np.zeros(free.shape, bool)
            target[b.cells[:, 0] - r0, b.cells[:, 1] - c0] = True
            for _ in range(MAX_SHADOW_GAP_CELLS + 1):  # grow through unseen cells only
                grown = cv2.dilate(front, kernel)
                if (grown.astype(bool) & target).any():
                    out.append((a.id, b.id))
                    break
                grown &= free
                grown |= front
                if (grown == front).all():
                    break
                front = grown
    return out
