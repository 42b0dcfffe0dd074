"""Figures of the CLI: Fig. 1 for any robot, the margins along a path, 3-D, sweeps."""

import math

from matplotlib import colormaps
from matplotlib.figure import Figure
from matplotlib.patches import PathPatch
from matplotlib.path import Path
import numpy as np

from wire_interference.analysis.path_check import path_margins
from wire_interference.analysis.section import interference_geometry

FIGURE_SUFFIXES = ('.png', '.svg')


def draw_section(robot, analysis, path, orientation='', points=()):
    """
    Write the figure of a SectionAnalysis to ``path`` (.png or .svg).

    The interference-free cells are shaded and numbered as in the JSON's ``cells``, their
    barriers drawn bold over the dashed lines, and each of ``points`` (x, y) marked with
    the cell it lies in (or where it lies otherwise: ``SectionAnalysis.place``).
    """
    figure = Figure(figsize=(8.0, 8.0))
    axes = figure.subplots()
    _draw_cells(axes, analysis)
    _draw_workspace(axes, analysis)
    _draw_body_regions(axes, analysis)
    _draw_interference(axes, robot, analysis)
    _draw_barriers(axes, analysis)
    _draw_points(axes, analysis, points)
    _decorate(axes, robot, analysis, orientation)
    figure.savefig(path, dpi=120, bbox_inches='tight')


def _draw_cells(axes, analysis):
    """Shade each cell in a light colour of its own, with its number; hatch the fragments."""
    colours = colormaps['Pastel1']
    for index, cell in enumerate(analysis.cells):
        colour = colours(index % colours.N)
        axes.add_patch(_patch(cell.polygon, facecolor=colour, alpha=0.6, edgecolor='none',
                              label='interference-free cells' if index == 0 else None))
        centre = cell.polygon.representative_point()
        axes.text(centre.x, centre.y, str(index), ha='center', va='center', fontsize=12,
                  fontweight='bold', color='dimgrey')
    for index, fragment in enumerate(analysis.fragments):
        axes.add_patch(_patch(fragment.polygon, facecolor='none', edgecolor='dimgrey',
                              hatch='//', linewidth=0.0,
                              label='fragments, not proved separate' if index == 0 else None))


def _draw_barriers(axes, analysis):
    """Draw the barriers, the lines that end inside a cell, bolder than cell borders."""
    parts = [part for cell in analysis.cells for barrier in cell.barriers
             for part in getattr(barrier, 'geoms', [barrier])]
    for k, part in enumerate(parts):
        style = {'color': 'black', 'label': None if k else 'barriers inside a cell'}
        if part.geom_type == 'Point':
            axes.plot(part.x, part.y, marker='o', markersize=5, linestyle='none', **style)
        else:
            x, y = part.xy
            axes.plot(x, y, linewidth=2.8, solid_capstyle='round', **style)


def _draw_points(axes, analysis, points):
    """Mark each point asked about with the cell it lies in, or where it lies."""
    for k, (x, y) in enumerate(points):
        place = analysis.place((x, y))
        axes.plot(x, y, marker='*', markersize=12, color='crimson',
                  label='points asked about' if k == 0 else None)
        axes.annotate(place, (x, y), xytext=(6, 6), textcoords='offset points',
                      color='crimson', fontsize=9)


def _draw_workspace(axes, analysis):
    for k, polygon in enumerate(analysis.workspace.geoms):
        for ring in [polygon.exterior, *polygon.interiors]:
            x, y = ring.xy
            axes.plot(x, y, color='black', linewidth=1.5,
                      label='workspace (wire lengths)' if k == 0 and ring is polygon.exterior
                      else None)


def _draw_body_regions(axes, analysis):
    """Shade the positions where a wire touches the end-effector (grey) or an obstacle."""
    shades = [(polygons, 'tab:grey', 'wire through the end-effector')
              for _, polygons in analysis.platform_regions]
    shades += [(polygons, 'tab:brown', 'wire through an obstacle')
               for _, _, polygons in analysis.obstacle_regions]
    labelled = set()
    for polygons, colour, label in shades:
        for polygon in polygons.geoms:
            axes.add_patch(_patch(polygon, facecolor=colour, alpha=0.15, edgecolor='none',
                                  label=None if label in labelled else label))
            labelled.add(label)


def _patch(polygon, **style):
    """Return a matplotlib patch of a shapely polygon, holes included."""
    rings = [polygon.exterior, *polygon.interiors]
    path = Path.make_compound_path(*(Path(np.asarray(ring.coords), closed=True)
                                     for ring in rings))
    return PathPatch(path, **style)


def _draw_interference(axes, robot, analysis):
    colours = colormaps['tab20']
    for index, section in enumerate(analysis.pair_sections):
        if section.empty or section.everywhere:
            continue
        colour = colours(index % 20)
        name = robot.pair_name(section.i, section.j)
        lines, points, regions = interference_geometry([section], analysis.extent)
        for line in lines:
            x, y = line.xy
            axes.plot(x, y, linestyle='--', color=colour, linewidth=1.2)
            _label(axes, line.interpolate(0.5, normalized=True), name, colour)
        for point in points:
            axes.plot(point.x, point.y, marker='x', color=colour, markersize=8)
            _label(axes, point, name, colour)
        for region in regions:
            if region.is_empty:
                continue
            x, y = region.exterior.xy
            axes.fill(x, y, facecolor=colour, alpha=0.25, edgecolor=colour, hatch='//')
            _label(axes, region.representative_point(), name, colour)


def _label(axes, point, text, colour):
    axes.annotate(text, (point.x, point.y), color=colour, fontsize=9, ha='center',
                  va='bottom', bbox={'boxstyle': 'round,pad=0.15', 'facecolor': 'white',
                                     'edgecolor': 'none', 'alpha': 0.7})


def _decorate(axes, robot, analysis, orientation):
    xmin, xmax, ymin, ymax = analysis.extent
    axes.set_xlim(xmin, xmax)
    axes.set_ylim(ymin, ymax)
    axes.set_aspect('equal')
    axes.set_xlabel(f'X [m] in frame {robot.frame_id!r}')
    axes.set_ylabel(f'Y [m] in frame {robot.frame_id!r}')
    axes.grid(True, linewidth=0.3)
    everywhere = [robot.pair_name(s.i, s.j) for s in analysis.pair_sections if s.everywhere]
    if everywhere:
        axes.text(0.02, 0.02, 'wires crossing at every position: ' + ', '.join(everywhere),
                  transform=axes.transAxes, color='red', fontsize=9)
    if analysis.workspace.is_empty:
        axes.text(0.5, 0.5, 'empty workspace section', transform=axes.transAxes,
                  ha='center', fontsize=12)
    axes.plot([], [], linestyle='--', color='grey', label='interference lines (pair i-j)')
    axes.legend(loc='upper right', fontsize=9)
    axes.set_title(f'Section Z = {analysis.z:g}{", " + orientation if orientation else ""}: '
                   f'{_cell_count(analysis)}', fontsize=11)


def _cell_count(analysis):
    count, fragments = len(analysis.cells), len(analysis.fragments)
    return (f'{count} interference-free cell{"s" if count != 1 else ""}'
            + (f', {fragments} fragment{"s" if fragments != 1 else ""}' if fragments else ''))


#: Samples per segment of the path figure (a picture: the check itself never samples).
PATH_SAMPLES = 40
#: The most violations of a path figure that get a label (all are marked).
PATH_LABELS = 20


def draw_path(robot, positions, quaternions, report, path):
    """
    Write the margins along a path to ``path``: path length of C on x, violations marked.

    The smallest wire–wire distance, body margin and length margin at evenly spaced poses;
    where C does not move (a pure rotation) the x axis is the segment index instead.
    """
    rows = path_margins(robot, positions, quaternions, PATH_SAMPLES)
    steps = np.linalg.norm(np.diff(positions, axis=0), axis=1)
    moving = steps.sum() > 0.0
    starts = np.concatenate([[0.0], np.cumsum(steps)]) if moving else np.arange(len(positions))

    def along(segment, fraction):
        step = steps[int(segment)] if moving else 1.0
        return starts[int(segment)] + fraction * step

    figure = Figure(figsize=(10.0, 4.5))
    axes = figure.subplots()
    x = np.array([along(s, f) for s, f in rows[:, :2]])
    for column, label, colour in ((2, 'wire–wire distance (smallest pair)', 'tab:blue'),
                                  (3, 'wire–body margin (smallest)', 'tab:orange'),
                                  (4, 'length margin (smallest wire)', 'tab:green')):
        if np.isfinite(rows[:, column]).any():
            axes.plot(x, rows[:, column], color=colour, linewidth=1.2, label=label)
    axes.axhline(0.0, color='black', linewidth=0.8)
    for k, violation in enumerate(report.violations):
        start = along(violation.segment, violation.fraction)
        colour = 'grey' if violation.kind.label == 'unresolved' else 'red'
        if violation.fraction_end is not None:
            axes.axvspan(start, along(violation.segment, violation.fraction_end),
                         color=colour, alpha=0.25)
        else:
            axes.axvline(start, color=colour, linewidth=1.0, linestyle='--')
        if k >= PATH_LABELS:
            continue
        what = (robot.pair_name(*violation.wires) if violation.wires is not None
                else 'tensions' if violation.wire is None else robot.wire_names[violation.wire])
        axes.annotate(f'{violation.kind.label} {what}', (start, 0.0),
                      xytext=(3, 12 + 12 * (k % 4)), textcoords='offset points',
                      color=colour, fontsize=8, rotation=0)
    for start in starts[1:-1]:
        axes.axvline(start, color='grey', linewidth=0.4, linestyle=':')
    axes.set_xlabel(f'path length of C [m] in frame {robot.frame_id!r}' if moving
                    else 'segment (C does not move)')
    axes.set_ylabel('margin [m]')
    axes.grid(True, linewidth=0.3)
    axes.legend(loc='upper right', fontsize=9)
    verdict = ('valid (certified)' if report.valid else
               'not valid' if report.certified else 'not valid (not certified)')
    axes.set_title(f'{len(positions)} poses: {verdict}, {len(report.violations)} '
                   f'violation(s), smallest margin {report.min_margin:.4g}', fontsize=11)
    figure.savefig(path, dpi=120, bbox_inches='tight')


def draw_workspace(analysis, path, orientation='', heights=6):
    """
    Write a stack of Z sections of a WorkspaceAnalysis to ``path`` (.png or .svg).

    Each section shows the boxes of the analysis that it cuts: every interference-free cell
    in a colour of its own, the same in every section (cell k as in the JSON's ``cells``),
    the walls (the pair interference regions) as dark lines, the boxes near a wall that are
    not resolved dark, the body regions orange, the boxes where the wires cannot hold the
    platform purple and the undecided boxes grey (with the boxes free but for tensions not
    proved held); fragments (parts not proved separate from a cell) in black.
    """
    from matplotlib.collections import LineCollection, PolyCollection
    from wire_interference.analysis.workspace import WorkspaceLeaf as Leaf
    leaves, pieces = analysis.leaves, analysis.pieces
    low, high = leaves['lower'], leaves['upper']
    z0, z1 = analysis.box[2], analysis.box[5]
    columns = 3
    rows = math.ceil(heights / columns)
    figure = Figure(figsize=(4.0 * columns, 4.0 * rows))
    grid = figure.subplots(rows, columns, squeeze=False)
    cell_of_leaf = np.full(len(low), -1)
    in_cell = pieces['cell'] >= 0  # a leaf split in two cells: its second half's cell
    cell_of_leaf[pieces['leaf'][in_cell]] = pieces['cell'][in_cell]
    fragment = np.zeros(len(low), dtype=bool)
    fragment[pieces['leaf'][pieces['fragment'] >= 0]] = True
    colours = colormaps['tab20']
    fixed = {Leaf.BODY: 'orange', Leaf.BODY_BORDER: 'orange', Leaf.WALLS: 'dimgrey',
             Leaf.UNDECIDED: 'lightgrey', Leaf.LENGTH_BORDER: 'lightgrey',
             Leaf.LIMIT_SPLIT: 'lightgrey', Leaf.REGION_SPLIT: 'orange',
             Leaf.TENSIONS: 'mediumpurple'}
    for axes, z in zip(grid.ravel(), z0 + (np.arange(heights) + 0.5) / heights * (z1 - z0)):
        shown = np.flatnonzero((low[:, 2] <= z) & (z < high[:, 2]) & (leaves['class'] != Leaf.OUT))
        rectangles = [[(low[k, 0], low[k, 1]), (high[k, 0], low[k, 1]),
                       (high[k, 0], high[k, 1]), (low[k, 0], high[k, 1])] for k in shown]
        faces = [colours(cell_of_leaf[k] % colours.N) if cell_of_leaf[k] >= 0
                 else 'black' if fragment[k] else fixed[int(leaves['class'][k])]
                 if leaves['held'][k] or leaves['class'][k] == Leaf.TENSIONS else 'lightgrey'
                 for k in shown]
        axes.add_collection(PolyCollection(rectangles, facecolors=faces, edgecolors='none'))
        walls = [_wall_trace(low[k], high[k], pieces['plane'][pieces['first'][k]], z)
                 for k in shown if leaves['class'][k] == Leaf.SPLIT]
        axes.add_collection(LineCollection([w for w in walls if w is not None],
                                           colors='black', linewidths=0.8))
        axes.set_xlim(analysis.box[0], analysis.box[3])
        axes.set_ylim(analysis.box[1], analysis.box[4])
        axes.set_aspect('equal')
        axes.set_title(f'Z = {z:.3g}', fontsize=10)
    for axes in grid.ravel()[heights:]:
        axes.set_axis_off()
    held = ', not held purple' if np.any(leaves['class'] == Leaf.TENSIONS) else ''
    figure.suptitle(f'{len(analysis.cells)} interference-free cell(s) in colours, '
                    f'{len(analysis.fragments)} fragment(s) black, walls black, body regions '
                    f'orange{held}, undecided grey. {orientation}', fontsize=11)
    figure.savefig(path, dpi=110, bbox_inches='tight')


def _wall_trace(low, high, plane, z):
    """Return the segment of a wall plane at height z inside a box's rectangle, or None."""
    a, b, c = plane[0], plane[1], plane[2] * z + plane[3]
    points = []
    for x in (low[0], high[0]):
        if b != 0.0 and low[1] <= -(a * x + c) / b <= high[1]:
            points.append((x, -(a * x + c) / b))
    for y in (low[1], high[1]):
        if a != 0.0 and low[0] <= -(b * y + c) / a <= high[0]:
            points.append((-(b * y + c) / a, y))
    return points[:2] if len(points) >= 2 else None


def draw_sweep(sweep, records, path):
    """
    Write a sweep's measure against its axis parameter to ``path`` (.png or .svg).

    One line per combination of the other varied parameters (the legend names it, up to
    ten); failed cases are left out.
    """
    others = [name for name in sweep.parameters if name != sweep.axis
              and len({record[name] for record in records}) > 1]
    lines = {}
    for record in records:
        if not record['error']:
            label = ', '.join(f'{name} {record[name]:g}' for name in others)
            lines.setdefault(label, []).append((record[sweep.axis], record[sweep.measure]))
    figure = Figure(figsize=(8.0, 5.0))
    axes = figure.subplots()
    for label, points in lines.items():
        x, y = zip(*sorted(points))
        axes.plot(x, y, marker='o', label=label or None)
    if 1 < len(lines) <= 10:
        axes.legend(fontsize='small')
    axes.set_xlabel(sweep.axis)
    axes.set_ylabel(sweep.measure)
    axes.set_title(f'{sweep.analysis}: {sweep.measure} against {sweep.axis} '
                   f'({len(records)} cases)')
    axes.grid(True, alpha=0.3)
    figure.savefig(path, dpi=110, bbox_inches='tight')
