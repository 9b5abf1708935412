# railstab — the two commands of the quick start: `make demo` and `make test` (the fast loop);
# `make test-all` runs the whole suite (CI), `make docs` builds the documentation site with its
# API reference into site/, `make lock` refreshes constraints.txt.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

CONSTRAINTS := constraints.txt
LOCK_VENV := .lock-venv

.PHONY: demo test test-all lint docs bench clean install lock

# the pinned install: every package (pip included) at its version in $(CONSTRAINTS), then
# `railstab warmup` compiles and caches the numba kernels once (about a minute)
$(STAMP): pyproject.toml $(CONSTRAINTS)
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet -c $(CONSTRAINTS) --upgrade pip
	$(BIN)/python -m pip install --quiet -c $(CONSTRAINTS) -e ".[dev,docs]"
	$(BIN)/railstab warmup
	touch $(STAMP)

install: $(STAMP)

# refresh $(CONSTRAINTS): a fresh venv, the unpinned install of .[dev,docs], its `pip freeze`
# (pip included, railstab itself and the venv's own setuptools left out); then `make install`
lock:
	rm -rf $(LOCK_VENV)
	$(PYTHON) -m venv $(LOCK_VENV)
	$(LOCK_VENV)/bin/python -m pip install --quiet --upgrade pip
	$(LOCK_VENV)/bin/python -m pip install --quiet -e ".[dev,docs]"
	{ echo "# Exact versions of everything pip installs for railstab[dev,docs] (pip included), from"; \
	  echo "# \`pip freeze\` of a fresh venv; the Makefile's install step uses it (pip install -c)."; \
	  echo "# Refresh with \`make lock\` (see README, Quick start)."; \
	  $(LOCK_VENV)/bin/python -c "import platform as p; print('# made on Python', \
	      p.python_version(), p.system(), p.machine())"; \
	  $(LOCK_VENV)/bin/python -m pip freeze --all --exclude-editable --exclude setuptools; \
	} > $(CONSTRAINTS).new
	mv $(CONSTRAINTS).new $(CONSTRAINTS)
	rm -rf $(LOCK_VENV)

demo: $(STAMP)
	$(BIN)/railstab demo --output-dir demo_output

lint: $(STAMP)
	$(BIN)/ruff check src tests bench

# the fast loop: ruff + every test not marked slow
test: $(STAMP) lint
	$(BIN)/python -m pytest -n 2 -m "not slow" tests

# ruff + the whole suite, slow validations included (what CI runs)
test-all: $(STAMP) lint
	$(BIN)/python -m pytest -n 2 tests

# the documentation site (docs/*.md and the API reference generated from the docstrings, see
# mkdocs.yml) into site/; --strict: any warning (a broken link, a docstring griffe cannot
# parse) fails the build
docs: $(STAMP)
	$(BIN)/python -m mkdocs build --strict --quiet

bench: $(STAMP)
	for b in bench/*.py; do $(BIN)/python $$b || exit 1; done

clean:
	rm -rf $(VENV) $(LOCK_VENV) demo_output site .pytest_cache
