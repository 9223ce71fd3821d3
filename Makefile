# The README's two commands: `make run` and `make test`. Both create .venv/ when it is missing.
VENV   := .venv
PY     := $(VENV)/bin/python
SAMPLE ?= ct-abdomen
PYTEST_ARGS ?=

.PHONY: run test bench mutants clean-venv

$(VENV)/.installed: pyproject.toml
	@test -x $(PY) || python3 -m venv $(VENV)
	$(PY) -m pip install -q --disable-pip-version-check --upgrade pip
	$(PY) -m pip install -q --disable-pip-version-check -e '.[test,bench,notebook,dist]'
	@touch $@

run: $(VENV)/.installed
	$(VENV)/bin/fcvr open --sample $(SAMPLE)

# Without a display the tests run under a virtual X server (the Qt window needs one).
test: $(VENV)/.installed
	@if [ -z "$${DISPLAY:-}" ] && command -v xvfb-run >/dev/null; then \
	  xvfb-run -a -s "-screen 0 1280x1024x24" $(PY) -m pytest $(PYTEST_ARGS); \
	else \
	  $(PY) -m pytest $(PYTEST_ARGS); \
	fi

# The mutation harness (mutants/): each wrong version of the maths must fail its tests; writes
# docs/mutants.md. Slow (one test run per mutant): not part of `make test`, which only checks
# that every mutant still applies (tests/test_mutants.py).
mutants: $(VENV)/.installed
	@if [ -z "$${DISPLAY:-}" ] && command -v xvfb-run >/dev/null; then \
	  xvfb-run -a -s "-screen 0 1280x1024x24" $(PY) mutants/run.py $(MUTANTS); \
	else \
	  $(PY) mutants/run.py $(MUTANTS); \
	fi

bench: $(VENV)/.installed
	$(VENV)/bin/fcvr bench

clean-venv:
	rm -rf $(VENV)
