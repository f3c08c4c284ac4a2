# One command builds what it needs and runs every test: `make test`.
PYTHON ?= python3
VENV   ?= .venv
VPY    := $(VENV)/bin/python

.PHONY: test test-rust test-python venv bench clean

test: test-rust test-python

test-rust:
	cargo test --workspace

$(VPY):
	$(PYTHON) -m venv $(VENV)
	$(VPY) -m pip install --quiet --upgrade pip

venv: $(VPY)
	$(VPY) -m pip install --quiet ".[test]"

test-python: venv
	cd tests/python && ../../$(VPY) -m mypy.stubtest vesselsim._native && ../../$(VPY) -m mypy -p vesselsim
	cd tests/python && ../../$(VPY) -m pytest -q -p no:cacheprovider --doctest-modules --pyargs vesselsim .

bench:
	cargo bench --bench fleet_step

clean:
	rm -rf target $(VENV)
