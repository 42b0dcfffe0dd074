"""
The total workspace against a sampled estimate of the truth (``workspace_oracle``).

The oracle shares no code with the analysis. Two questions: is what the analysis proves
free really free (every point of its free boxes, at every orientation of a grid of the set),
and is the proof useful (its free volume near the estimate, not a lower bound of 0 where the
truth is far from 0). The estimates are seeded, so the thresholds are not a matter of luck:
they are issue 36's 90 %, which the analysis reaches at the default resolutions
(docs/analysis.md, "How tight", gives the figures: 96.2 % and 90.9 %).
"""

import numpy as np
import pytest
from robots import paper_robot

from wire_interference.analysis.orientation_sets import euler_box
from wire_interference.analysis.total_workspace import analyse_total_workspace, TotalLeaf
import workspace_oracle

#: (bodies, the centre orientation, the spread, the share of the estimate proved at least).
CASES = {'wires +-1 deg': (False, (70.0, 30.0, 0.0), 1.0, 0.9),
         'plate +-1 deg': (True, (20.0, 30.0, 0.0), 1.0, 0.9)}
#: Positions the estimate draws, and grid orientations per Euler angle.
DRAWS, STEPS = 20_000, 5


@pytest.fixture(scope='module', params=sorted(CASES))
def case(request):
    bodies, centre, spread, share = CASES[request.param]
    robot = paper_robot(bodies)
    analysis = analyse_total_workspace(robot, euler_box(centre, (spread,) * 3))
    grid = workspace_oracle.euler_grid(centre, (spread,) * 3, STEPS)
    return robot, bodies, grid, analysis, share


@pytest.mark.slow
def test_what_is_proved_free_is_free_by_the_oracle(case):
    robot, bodies, (rotations, neighbours), analysis, _ = case
    leaves = analysis.leaves
    rows = np.flatnonzero(leaves['class'] == TotalLeaf.FREE)
    generator = np.random.default_rng(3)
    chosen = generator.choice(rows, size=5000)
    points = leaves['lower'][chosen] + generator.random((len(chosen), 3)) * (
        leaves['upper'][chosen] - leaves['lower'][chosen])
    free = workspace_oracle.free_positions(robot, rotations, neighbours, points, bodies)
    assert free.all(), points[~free][:5]


@pytest.mark.slow
def test_the_bounds_hold_the_estimate_and_the_lower_one_is_near_it(case):
    robot, bodies, (rotations, neighbours), analysis, share = case
    estimate, low, high = workspace_oracle.estimate(robot, rotations, neighbours, analysis.box,
                                                    DRAWS, bodies=bodies)
    volumes = analysis.volumes
    assert volumes['free'] <= high, (volumes['free'], high)
    assert volumes['free_upper'] >= low
    assert volumes['free'] >= share * estimate, (volumes['free'], estimate)
