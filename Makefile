# The two entry points of README.md. Everything runs from a local virtual environment.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: solve test test-fast bench docs results clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

solve: $(STAMP)
	$(BIN)/admsel solve problems/peg.yaml

# the whole suite (CI), on two worker processes, each test file on one worker (the site is built once);
# files in collection order, so that the longest (tests/test_docs.py, conftest.FIRST) starts first
test: $(STAMP)
	OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 $(BIN)/python -m pytest -n 2 --dist loadfile --no-loadscope-reorder

# the quick tier while working: every test but the slow ones (under 2 minutes on 2 cores)
test-fast: $(STAMP)
	$(BIN)/python -m pytest -m "not slow"

bench: $(STAMP)
	$(BIN)/python benchmarks/solve.py

# The documentation site, into site/ (executes docs/tutorial.ipynb: about 1.5 minutes); open site/index.html.
docs: $(STAMP)
	NO_MKDOCS_2_WARNING=1 $(BIN)/mkdocs build --strict

# Regenerate the committed solve, verify and bound reports in results/ (about 4 minutes; only timing fields change
# unless the code or a spec did). The sweep and the simulation table have their own commands
# in README (minutes each).
results: $(STAMP)
	$(BIN)/admsel solve problems/peg.yaml --quiet
	$(BIN)/admsel solve problems/peg.yaml --no-jam -o results/peg-nojam.json --quiet
	@# the sliding optimum jams above mu = 1.084, so the rigid check fails (exit 1) by design
	$(BIN)/admsel verify results/peg.json --model rigid --grid 25,25,9 --largest-mu --quiet; test $$? -eq 1
	$(BIN)/admsel verify results/peg.json --model sliding -o results/peg.verify-sliding.json --quiet
	$(BIN)/admsel verify results/peg-nojam.json -o results/peg-nojam.verify.json --quiet
	$(BIN)/admsel bound problems/peg.yaml --quiet
	$(BIN)/admsel solve problems/peg-frictionless.yaml --quiet
	$(BIN)/admsel verify results/peg-frictionless.json --model rigid --quiet
	@# the whole-insertion guarantee (docs/insertion.md) of the three problems as a user gets it (the tube, the
	@# default condition limit 1000), and its sampled check; the peg's also without the limit, under the V-measure
	@# (the rigid optimum committed before the tube: docs/conditions.md, section 7)
	for p in peg peg-asymmetric; do \
	  $(BIN)/admsel solve problems/$$p.yaml --guarantee insertion -o results/$$p-insertion.json --quiet && \
	  $(BIN)/admsel verify results/$$p-insertion.json -o results/$$p-insertion.verify.json --quiet || exit 1; \
	done
	@# the hexagon's tapered sides lie flush on its tapered walls at theta = 0 down to a zero-length segment, where no
	@# face contact is certified: infeasible (exit 1) by design (docs/limitations.md)
	$(BIN)/admsel solve problems/hexagon.yaml --guarantee insertion -o results/hexagon-insertion.json --quiet; \
	  test $$? -eq 1
	$(BIN)/admsel solve problems/peg.yaml --guarantee insertion --max-condition 250 -o results/peg-insertion-250.json \
	  --quiet
	$(BIN)/admsel solve problems/peg.yaml --guarantee insertion --funnel measure --max-condition none \
	  -o results/peg-insertion-unlimited.json --quiet
	$(BIN)/admsel verify results/peg-insertion-unlimited.json -o results/peg-insertion-unlimited.verify.json --quiet
	@# the paper's pipeline as printed (docs/reproduction.md): literally it is infeasible (exit 1) by design
	for f in eq13 eq11; do \
	  $(BIN)/admsel solve problems/peg.yaml --conditions printed --printed-f2p $$f \
	    -o results/peg-printed$$(test $$f = eq11 && echo -eq11).json --quiet; test $$? -eq 1 || exit 1; \
	  $(BIN)/admsel solve problems/peg.yaml --conditions printed --printed-f2p $$f --printed-repair sub-boxes \
	    -o results/peg-printed-sub$$(test $$f = eq11 && echo -eq11).json --quiet || exit 1; \
	done
	@# Section VI's width-1 two-point delta box (reading R7)
	$(BIN)/admsel solve problems/peg.yaml --conditions printed --printed-repair sub-boxes \
	  --set two_point_delta_box=paper -o results/peg-printed-sub-r7.json --quiet
	$(BIN)/admsel verify results/peg-printed-sub.json --model rigid -o results/peg-printed-sub.verify.json --quiet
	@# the corrected-F2p optimum jams (rigid check fails, exit 1) by design
	$(BIN)/admsel verify results/peg-printed-sub-eq11.json --model rigid -o results/peg-printed-sub-eq11.verify.json --quiet; \
	  test $$? -eq 1
	@# an A that satisfies the printed (13) rows of the two-point states and jams (docs/reproduction.md)
	$(BIN)/admsel verify problems/peg.yaml --A results/printed-13-counterexample.A.json --mu 1.0 \
	  -o results/printed-13-counterexample.verify.json --quiet; test $$? -eq 1
	$(BIN)/admsel verify problems/peg.yaml --A results/printed-13-counterexample.A.json --mu 1.0 --model sliding \
	  -o results/printed-13-counterexample.verify-sliding.json --quiet
	@# the problems table of README (scripts/problems_table.py); a rigid check may fail (exit 1)
	for p in peg-auto peg-asymmetric hexagon; do \
	  $(BIN)/admsel enumerate problems/$$p.yaml --quiet && \
	  $(BIN)/admsel solve problems/$$p.yaml --quiet && \
	  $(BIN)/admsel solve problems/$$p.yaml --no-jam -o results/$$p-nojam.json --quiet && \
	  for r in $$p $$p-nojam; do \
	    $(BIN)/admsel verify results/$$r.json --model rigid -o results/$$r.verify.json --quiet; test $$? -le 1 || exit 1; \
	    $(BIN)/admsel verify results/$$r.json --model sliding -o results/$$r.verify-sliding.json --quiet || exit 1; \
	  done || exit 1; \
	done
	@# one A for every geometry of a tolerance box (docs/conditions.md, section 8): the walls each within +-0.02;
	@# each optimum verified on a 3-point grid of the box (9 geometries, each with its own states)
	$(BIN)/admsel solve problems/peg-tolerances.yaml --quiet
	$(BIN)/admsel solve problems/peg-tolerances.yaml --no-jam -o results/peg-tolerances-nojam.json --quiet
	$(BIN)/admsel verify results/peg-tolerances.json --quiet
	$(BIN)/admsel verify results/peg-tolerances-nojam.json --quiet
	@# the whole insertion over the same box (docs/insertion.md, "Over a tolerance box")
	$(BIN)/admsel solve problems/peg-tolerances.yaml --guarantee insertion -o results/peg-tolerances-insertion.json \
	  --quiet
	$(BIN)/admsel verify results/peg-tolerances-insertion.json -o results/peg-tolerances-insertion.verify.json --quiet
	@# walls and chamfers (edge offsets): 16 corners, each optimum verified at them and the nominal drawing
	$(BIN)/admsel solve problems/peg-tolerances-chamfer.yaml --quiet
	$(BIN)/admsel solve problems/peg-tolerances-chamfer.yaml --no-jam -o results/peg-tolerances-chamfer-nojam.json --quiet
	$(BIN)/admsel solve problems/peg-tolerances-chamfer.yaml --guarantee insertion \
	  -o results/peg-tolerances-chamfer-insertion.json --quiet
	$(BIN)/admsel verify results/peg-tolerances-chamfer.json --quiet
	$(BIN)/admsel verify results/peg-tolerances-chamfer-nojam.json --quiet
	$(BIN)/admsel verify results/peg-tolerances-chamfer-insertion.json \
	  -o results/peg-tolerances-chamfer-insertion.verify.json --quiet
	@# the same walls and the peg within dy +-0.01 in the gripper (docs/conditions.md, section 8.1): 27 geometries
	$(BIN)/admsel solve problems/peg-grip.yaml --quiet
	$(BIN)/admsel solve problems/peg-grip.yaml --no-jam -o results/peg-grip-nojam.json --quiet
	$(BIN)/admsel verify results/peg-grip.json --quiet
	$(BIN)/admsel verify results/peg-grip-nojam.json --quiet

clean:
	rm -rf $(VENV) site
