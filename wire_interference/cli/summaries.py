"""The text summaries of the CLI's commands: what each prints for a person to read."""

from wire_interference.analysis.path_check import describe


def section_summary(robot, analysis, document, figure):
    crossing = [entry['name'] for entry in document['interference_lines']
                if entry['segments'] or entry['points'] or entry['regions']]
    everywhere = [entry['name'] for entry in document['interference_lines']
                  if entry['everywhere']]
    lines = [f'section Z = {analysis.z:g} of {robot.wire_count} wires in {robot.frame_id!r}: '
             f'workspace area {analysis.workspace.area:.6g}, '
             f'{len(analysis.cells)} interference-free cell(s)'
             + (f' and {len(analysis.fragments)} fragment(s) not proved separate from one, '
                f'area {sum(f.polygon.area for f in analysis.fragments):.4g} in all'
                if analysis.fragments else ''),
             f'pairs with interference lines in the extent: {", ".join(crossing) or "none"}']
    if everywhere:
        lines.append(f'pairs crossing at every position: {", ".join(everywhere)}')
    for key, what in (('platform_regions', 'the end-effector'), ('obstacle_regions', None)):
        for entry in document[key]:
            if entry['area'] > 0.0:
                body = what or f'obstacle {entry["obstacle"]!r}'
                lines.append(f'wire {entry["name"]} meets {body} on an area of '
                             f'{entry["area"]:.4g} of the extent')
    for entry in document.get('located', []):
        x, y = entry['point']
        lines.append(f'point ({x:g}, {y:g}): {entry["where"]}')
    if figure is not None:
        lines.append(f'figure written to {figure}')
    return '\n'.join(lines)


def total_workspace_summary(robot, document):
    """Return what ``total-workspace`` prints: the run, the volumes, the cells."""
    volumes = document['volumes']
    lines = [f'total orientation workspace of {robot.wire_count} wires in {robot.frame_id!r}'
             f' over the {document["orientations"]["description"]} at resolutions '
             f'{document["resolution"]:g} and {document["angle_resolution_degrees"]:g} deg: '
             f'{document["seconds"]:.3g} s, {document["leaf_count"]} boxes, '
             f'{document["evaluations"]} poses evaluated',
             f'volumes: box {volumes["box"]:.6g}; free for every orientation, proved '
             f'{volumes["free"]:.6g}, at most {volumes["free_upper"]:.6g}; proved out '
             f'{volumes["out"]:.6g}; witnessed not free (partly) {volumes["witnessed"]:.6g}; '
             f'undecided {volumes["undecided"]:.6g}']
    if robot.statics is not None:
        lines.append('tensions not analysed over a set of orientations: the free volume is '
                     'of the lengths and interference (workspace, at one orientation, has them)')
    lines += cell_lines(document)
    for entry in document.get('located', []):
        lines.append(f'point {point_text(entry["point"])}: {entry["where"]}')
    lines += connection_lines(document)
    return '\n'.join(lines)


def workspace_summary(robot, document, figure):
    """Return what ``workspace`` prints: the run, the volumes, the cells."""
    volumes = document['volumes']
    feasible = volumes['length_feasible']
    lines = [f'workspace of {robot.wire_count} wires in {robot.frame_id!r} at resolution '
             f'{document["resolution"]:g}: {document["seconds"]:.3g} s, '
             f'{document["leaf_count"]} boxes',
             f'volumes: box {volumes["box"]:.6g}; length-feasible {feasible:.6g} to '
             f'{volumes["length_feasible_upper"]:.6g}; in a body region {volumes["body"]:.6g}'
             f'; free {volumes["free"]:.6g} to {volumes["free_upper"]:.6g}; undecided '
             f'{volumes["undecided"]:.6g}, and {volumes["walls_unresolved"]:.6g} free but '
             'near a wall not resolved']
    if robot.statics is not None:
        lines.append(f'tensions: the wires cannot hold the platform on {volumes["tensions"]:.6g}'
                     f' proved; {volumes["tensions_unproved"]:.6g} free of interference and '
                     'within the lengths is not proved held (in the undecided)')
    undecided, upper = volumes['undecided'], volumes['length_feasible_upper']
    if volumes['body'] > 0.0:
        lines.append(f'the body regions take {volumes["body"] / upper:.1%} to '
                     f'{(volumes["body"] + undecided) / upper:.1%} of the length-feasible '
                     'volume')
    lines += cell_lines(document)
    if document['crossing_everywhere']:
        lines.append('pairs crossing at every position: '
                     + ', '.join(document['crossing_everywhere']))
    for entry in document.get('located', []):
        lines.append(f'point {point_text(entry["point"])}: {entry["where"]}')
    lines += connection_lines(document)
    if figure is not None:
        lines.append(f'figure written to {figure}')
    return '\n'.join(lines)


def connection_lines(document):
    """Return the lines of a workspace's answer to ``--connect`` (none without it)."""
    entry = document.get('connection')
    if entry is None:
        return []
    lines = [f'from {point_text(entry["start"])} to {point_text(entry["end"])}: '
             f'{entry["answer"].upper()}, {entry["reason"]}']
    if 'witness_file' in entry:
        lines.append(f'witness path written to {entry["witness_file"]}')
    return lines


def cell_lines(document):
    """Return the lines of a workspace's cells and fragments (its document's)."""
    cells, fragments, free = document['cells'], document['fragments'], document['volumes']['free']
    lines = [f'{len(cells)} interference-free cell(s), proved separate from each other'
             + (f'; the largest holds {cells[0]["volume"] / free:.1%} of the free volume'
                if cells and free > 0.0 else '')]
    if fragments:
        lines.append(f'{len(fragments)} fragment(s), not proved separate from a cell, '
                     f'{sum(f["volume"] for f in fragments):.6g} in all')
    for index, cell in enumerate(cells[:10]):
        lines.append(f'  cell {index}: volume {cell["volume"]:.6g} to '
                     f'{cell["volume_upper"]:.6g}, point {point_text(cell["point"])}')
    if len(cells) > 10:
        lines.append(f'  ... and {len(cells) - 10} more (all in the JSON)')
    return lines


def point_text(point):
    """Return a point as the summaries write it."""
    return '(' + ', '.join(f'{v:.4g}' for v in point) + ')'


def path_summary(robot, report, document, figure):
    verdict = ('valid (certified)' if document['valid'] else
               'NOT VALID' if document['certified'] else 'NOT VALID (not certified)')
    at = document['min_margin_at']
    lines = [f'path of {document["segments_checked"]} segment(s) in {robot.frame_id!r}: '
             f'{verdict}; {document["pieces"]} pieces checked at resolution '
             f'{document["resolution"]:g}; smallest margin {document["min_margin"]:.6g} at '
             f'segment {at["segment"]}, fraction {at["fraction"]:.4f}']
    lines += [f'  {describe(robot, violation)}' for violation in report.violations]
    if document['violations_left_out']:
        lines.append(f'  ... and {document["violations_left_out"]} more')
    if figure is not None:
        lines.append(f'figure written to {figure}')
    return '\n'.join(lines)


def check_table(document):
    lines = [f'pose {document["position"]} in {document["frame_id"]!r}: '
             f'{"INTERFERENCE" if document["interference"] else "no interference"}, '
             f'{"lengths within limits" if document["within_limits"] else "LENGTH LIMIT"}'
             f', smallest margin {document["min_margin"]:.6g}',
             'wire  length      margin      state           end-effector        obstacles']
    for wire in document['wires']:
        platform = wire.get('platform')
        body = f'{platform["state"]} {platform["margin"]:.4g}' if platform else '-'
        obstacles = ', '.join(f'{o["obstacle"]}: {o["state"]} {o["margin"]:.4g}'
                              for o in wire['obstacles']) or '-'
        lines.append(f'{wire["name"]:<5} {wire["length"]:<11.6g} {wire["length_margin"]:<11.4g} '
                     f'{wire["length_state"]:<15} {body:<19} {obstacles}')
    lines.append('pair  kind          distance    margin      state')
    for pair in document['pairs']:
        lines.append(f'{pair["name"]:<5} {pair["kind"]:<13} {pair["distance"]:<11.4g} '
                     f'{pair["margin"]:<11.4g} {pair["state"]}')
    if 'tensions' in document:
        lines.extend(tension_lines(document['tensions']))
    return '\n'.join(lines)


def tension_lines(entry):
    """Return the lines of a pose's tensions (``documents.tension_entry``)."""
    if entry['state'] == 'singular':
        return ['tensions: SINGULAR: the wires cannot balance every wrench (W is rank '
                'deficient)']
    held = 'held' if entry['state'] == 'held' else 'NOT HELD'
    limits = ', '.join([f'{name} at max' for name in entry['at_max_tension']]
                       + [f'{name} at min' for name in entry['at_min_tension']]) or 'none'
    lines = [f'tensions: {held}, capacity margin {entry["capacity_margin"]:.6g} N (static '
             f'{entry["static_margin"]:.6g} N); limiting facet: {limits}']
    if entry['tensions'] is None:
        lines.append('tension distribution: none (gravity alone cannot be held)')
    else:
        lines.append('tension distribution (N, nearest the middle of the limits): ' + ', '.join(
            f'{tension:.1f}' for tension in entry['tensions']))
    return lines
