# Set-up and checks of wire_interference. `make demo` and `make test` each create the venv
# they need (.venv, pinned versions from requirements/venv.txt) and install the package in it.

# DDS stays on loopback for everything started from here (../shared/ros-jazzy-from-pip.md);
# each target may override the domain id, tests choose their own per run.
export ROS_AUTOMATIC_DISCOVERY_RANGE := LOCALHOST
export ROS_DOMAIN_ID ?= 61
export ROS_PYTHON_CHECK_FIELDS := 1

PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
SOURCES := setup.py setup.cfg package.xml $(wildcard wire_interference/*.py wire_interference/*/*.py) \
           $(wildcard config/*.yaml config/*.csv config/*.rviz) $(wildcard launch/*.py) resource/wire_interference

.PHONY: venv demo test test-core test-numba-oldest lint bench bench-smoke bench-against soak clean

venv: $(VENV)/.package

$(VENV)/.requirements: requirements/venv.txt
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --disable-pip-version-check -r requirements/venv.txt
	touch $@

$(VENV)/.package: $(VENV)/.requirements $(SOURCES)
	rm -rf build *.egg-info
	$(BIN)/pip install --quiet --disable-pip-version-check --no-deps --force-reinstall .
	rm -rf build *.egg-info
	touch $@

demo: venv
	mkdir -p docs out
	$(BIN)/wire-interference section --params-file config/merlet2004_6wire.yaml --no-bodies \
	    --z 0 --euler 70 30 0 --figure docs/fig1_merlet2004.png --json out/fig1_merlet2004.json \
	    --point 0 0 --point 2.5 2.5
	$(BIN)/wire-interference section --params-file config/merlet2004_6wire.yaml \
	    --z 0 --euler 70 30 0 --figure docs/fig1_merlet2004_plate.png \
	    --json out/fig1_merlet2004_plate.json
	$(BIN)/wire-interference section --params-file config/merlet2004_6wire.yaml \
	    --z 0 --euler 20 30 0 --figure docs/section_psi20_plate.png
	$(BIN)/wire-interference check --params-file config/merlet2004_6wire.yaml \
	    --pose 0 0 0 --euler 20 30 0 --warning-distance 0.05
	@echo '--- the second limit, wire tensions: CoGiRo (8 wires, 91 kg) at the centre and in a corner'
	$(BIN)/wire-interference check --params-file config/cogiro.yaml --pose 0 0 2 --euler 0 0 0 \
	    > out/cogiro_centre.txt; tail -n 2 out/cogiro_centre.txt
	$(BIN)/wire-interference check --params-file config/cogiro.yaml --pose 6 4 0.5 \
	    --euler 0 0 0 > out/cogiro_corner.txt; test $$? = 1 && tail -n 2 out/cogiro_corner.txt
	@echo "--- the second limit in 3-D: where CoGiRo's wires hold it in its box, empty and with 300 kg"
	$(BIN)/wire-interference workspace --params-file config/cogiro.yaml --euler 0 0 0 \
	    --box -7 -5 0 7 5 5 --resolution 0.12 --figure docs/workspace_cogiro.png
	$(BIN)/wire-interference workspace --params-file config/cogiro.yaml --euler 0 0 0 \
	    --box -7 -5 0 7 5 5 --resolution 0.12 --payload 300
	@echo "--- the paper's question in 3-D: the cells at Fig. 1's orientation, wires only"
	$(BIN)/wire-interference workspace --params-file config/merlet2004_6wire.yaml --no-bodies \
	    --euler 70 30 0 --figure docs/workspace_merlet2004.png --json out/workspace_fig1.json
	@echo '--- and what the plate takes away at psi = 20, theta = 30'
	$(BIN)/wire-interference workspace --params-file config/merlet2004_6wire.yaml \
	    --euler 20 30 0 --json out/workspace_plate.json
	@echo '--- a planned path whose waypoints are clear but whose motion crosses a line (exit 1)'
	$(BIN)/wire-interference path --params-file config/merlet2004_6wire.yaml --no-bodies \
	    --path config/merlet2004_path.csv --figure docs/path_merlet2004.png; test $$? = 1
	@echo '--- a design sweep on a local Dask cluster (a second run resumes from its journal)'
	$(BIN)/wire-interference sweep --params-file config/merlet2004_6wire.yaml \
	    --sweep config/merlet2004_sweep.yaml --out out/sweep
	@echo '--- the live monitor, driven across an interference line by the demo pose source'
	$(BIN)/interference_monitor --ros-args --params-file config/merlet2004_6wire.yaml \
	    > out/monitor.log 2>&1 & monitor=$$!; \
	trap 'kill $$monitor 2>/dev/null' EXIT; \
	$(BIN)/demo_pose_source --params-file config/merlet2004_6wire.yaml || { \
	    echo '--- the end of the monitor log, out/monitor.log'; tail -n 40 out/monitor.log; exit 1; }

test: venv
	$(BIN)/python -m pytest test

# The pure core's tests alone, for quick feedback: neither a node nor a slow run (markers in
# setup.cfg), 10 examples per property (make test draws 60).
test-core: venv
	HYPOTHESIS_PROFILE=$${HYPOTHESIS_PROFILE:-quick} $(BIN)/python -m pytest -q \
	    -m 'not ros and not slow' test

# The core's tests (no ROS) on the oldest numba and numpy the project supports, in a venv of
# their own (requirements/numba-oldest.txt) with a kernel cache of its own.
OLDEST := .venv-numba-oldest
CORE_TESTS := test_kernels test_kernel_cache test_monitor test_evaluation test_crossing \
              test_section test_interference_lines test_body_interference test_wire_pair \
              test_polyhedron test_body_sections test_path_check
$(OLDEST)/.requirements: requirements/numba-oldest.txt
	$(PYTHON) -m venv $(OLDEST)
	$(OLDEST)/bin/pip install --quiet --disable-pip-version-check -r requirements/numba-oldest.txt
	touch $@

test-numba-oldest: $(OLDEST)/.requirements $(SOURCES)
	rm -rf build *.egg-info
	$(OLDEST)/bin/pip install --quiet --disable-pip-version-check --no-deps --force-reinstall .
	rm -rf build *.egg-info
	NUMBA_CACHE_DIR=$(CURDIR)/$(OLDEST)/numba-cache $(OLDEST)/bin/python -m pytest -q \
	    -p no:cacheprovider $(patsubst %,test/%.py,$(CORE_TESTS))

# flake8 and pep257 with ament's configuration, exactly as the tests run them.
lint: venv
	$(BIN)/python -m pytest -q test/test_flake8.py test/test_pep257.py

# The node under random poses and parameter updates, SOAK_SEEDS runs of SOAK_MINUTES each.
SOAK_MINUTES ?= 3
SOAK_SEEDS ?= 3
soak: venv
	cd test && ../$(BIN)/python soak.py --minutes $(SOAK_MINUTES) --seeds $(SOAK_SEEDS)

# The benchmark's own peer (pycapacity), beside the venv's pins: requirements/bench.txt.
$(VENV)/.bench: $(VENV)/.requirements requirements/bench.txt
	$(BIN)/pip install --quiet --disable-pip-version-check -r requirements/bench.txt
	touch $@

bench: venv $(VENV)/.bench
	cd bench && ../$(BIN)/python run.py

bench-smoke: venv $(VENV)/.bench
	mkdir -p out
	cd bench && ../$(BIN)/python run.py --smoke --output ../out/bench-smoke.json

# Monitor.pose beside the package of another revision (git history needed), alternating.
REV ?= 71bb45f
bench-against: venv $(VENV)/.bench
	cd bench && ../$(BIN)/python side_by_side.py $(REV)

clean:
	rm -rf $(VENV) $(OLDEST) build install log out *.egg-info .pytest_cache .hypothesis
