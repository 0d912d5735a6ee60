# granmix_sym: two commands on a fresh machine: `make demo` and `make test`.
PY      ?= python3
VENV    := .venv
VPY     := $(VENV)/bin/python
STAMP   := $(VENV)/.installed

.PHONY: all demo test check generate bench figures latex lint clean-venv

all: generate

# the C library (setup.py) is compiled by the install: rebuilt when its sources change
$(STAMP): pyproject.toml setup.py $(wildcard src/granmix_sym/csrc/*.c src/granmix_sym/include/*.h generated/c/*.h)
	test -x $(VPY) || $(PY) -m venv $(VENV)
	$(VPY) -m pip install -q --upgrade pip
	$(VPY) -m pip install -q -e '.[dev]'
	touch $(STAMP)

# regenerate kernels + LaTeX whose sources changed (content hashes; ~1 s when nothing changed)
generate: $(STAMP)
	$(VPY) -m granmix_sym.codegen

# drift check: regenerate from scratch into a temp dir and diff against generated/
check: $(STAMP)
	$(VPY) -m granmix_sym.codegen --check

test: $(STAMP)
	$(VPY) -m pytest -q

demo: generate
	$(VPY) -m granmix_sym.demo

bench: $(STAMP)
	$(VPY) -m bench

figures: $(STAMP)
	$(VPY) -m granmix_sym.figures

latex: generate
	$(VPY) -m granmix_sym.codegen --latex-pdf

lint: $(STAMP)
	$(VPY) -m ruff check src derivations tests bench

clean-venv:
	rm -rf $(VENV)
