# SPDX-License-Identifier: MIT
# Two commands for a newcomer: `make run` and `make test`. Both create .venv on first use from
# the pinned requirements.lock, and compile the engine for the shipped scenes into its cache.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
export RERUN_TELEMETRY_ENABLED := false

.PHONY: run run-live simulate test bench bench-lammps reproduce venv lock clean

# ROS interface packages no index serves as Jazzy wheels (tf2_msgs for /tf_static,
# simulation_interfaces for the simulation standard's services), vendored and compiled into
# .venv by tools/build_interfaces.py (needs gcc and g++; it does nothing when the install is up
# to date)
INTERFACES := vendor/tf2_msgs vendor/simulation_interfaces

$(STAMP): requirements.lock setup.py setup.cfg package.xml tools/build_interfaces.py \
		$(shell find $(INTERFACES) -type f)
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -r requirements.lock
	$(BIN)/python tools/build_interfaces.py $(INTERFACES)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check --no-deps \
		--no-build-isolation -e .
	$(BIN)/sawtooth-twin compile
	touch $(STAMP)

venv: $(STAMP)

# the twin and a shaker commander over ROS 2, recorded under runs/ and converted for rerun
run: $(STAMP)
	$(BIN)/sawtooth-twin demo --scene standard --profile step --duration 12

# the same, at real time, streamed live to a rerun viewer it opens
run-live: $(STAMP)
	$(BIN)/sawtooth-twin demo --scene standard --profile step --duration 12 \
		--real-time-factor 1 --rerun-spawn

# the engine alone: 20 s of the standard scene, its observables and its speed
simulate: $(STAMP)
	$(BIN)/sawtooth-twin simulate --scene standard --duration 20

# every core (pytest-xdist), a test file per worker at a time (tests/conftest.py)
test: $(STAMP)
	$(BIN)/python -m pytest -n auto --dist loadfile

bench: $(STAMP)
	$(BIN)/python bench/engine_speed.py
	$(BIN)/python bench/startup.py

# Cross-check and speed against LAMMPS (needs `lmp`: apt-get install lammps); about 20 minutes.
bench-lammps: $(STAMP)
	$(BIN)/python -m bench.lammps.run --profile

# The paper's figures: every sweep of docs/reproduction/README.md (each figure under the three
# readings of Table I), then the plots. Sweeps resume from their CSVs, so with the committed CSVs
# this only redraws; delete them to recompute (README.md there gives each sweep's run time).
REPRO := docs/reproduction
SWEEPS := fig2 fig2_ghosts fig2_wall fig4 fig5 fig5_wall fig5_ghosts fig6 fig6_width fig6_frequency fig7 fig7_ghosts undamped \
	calibrate_restitution calibrate_others fig2_w20_table1 calibrate_width calibrate_dilute fig6_fine
reproduce: $(STAMP)
	for s in $(SWEEPS); do \
		$(BIN)/sawtooth-twin sweep $$s --out $(REPRO)/$$s.csv || exit 1; done
	$(BIN)/sawtooth-twin sweep integrator_check --out $(REPRO)/integrator_check_gear5.csv
	$(BIN)/sawtooth-twin sweep integrator_check --method verlet --dt 2e-4 \
		--out $(REPRO)/integrator_check_verlet.csv
	$(BIN)/sawtooth-twin figures --data $(REPRO)

# Re-resolve requirements.txt into requirements.lock: every distribution pip would download.
# (pip freeze would also list the ROS message packages that the ROS wheels register themselves,
# which no index serves.)
lock:
	rm -rf /tmp/sawtooth-lock && $(PYTHON) -m venv /tmp/sawtooth-lock
	/tmp/sawtooth-lock/bin/pip install --quiet --dry-run --ignore-installed \
		--report /tmp/sawtooth-lock/report.json -r requirements.txt
	$(PYTHON) -c "import json; r = json.load(open('/tmp/sawtooth-lock/report.json')); \
		pins = sorted(f\"{i['metadata']['name']}=={i['metadata']['version']}\" for i in r['install']); \
		open('requirements.lock', 'w').write('\\n'.join(pins) + '\\n')"

clean:
	rm -rf $(VENV) build *.egg-info
