PYTHON ?= python3.11
VENV   ?= .venv
BIN    := $(VENV)/bin

.PHONY: install test test-fast lint serve clean clients fuzz bench

install:
	@command -v $(PYTHON) >/dev/null || { echo "$(PYTHON) not found: install Python 3.11 (apt-get install python3.11 python3.11-venv)"; exit 1; }
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip setuptools wheel
	bash tools/install_pracmln.sh $(VENV)
	$(BIN)/pip install --quiet -e '.[dev]'
	# the generated client (a remote Advisor calls through it; see pyproject.toml) declares
	# httpx<0.29 but works with the service's httpx
	$(BIN)/pip install --quiet --no-deps ./clients/python
	$(BIN)/python -c "import service.advisor.remote"
	@if command -v npm >/dev/null; then npm ci --prefix clients/typescript --no-audit --no-fund; \
	 else echo "npm not found: the TypeScript client test will be skipped"; fi
	@bash tools/install_debian_package.sh chromium "browser test (or AFFIRL_CHROMIUM)" chromium chromium-browser
	@bash tools/install_debian_package.sh wrk "throughput benchmark" wrk
	@bash tools/install_debian_package.sh postgresql "PostgreSQL tests (or AFFIRL_PG_BIN)" initdb '/usr/lib/postgresql/*/bin/initdb'
	@command -v java >/dev/null || { echo; echo "No Java runtime on PATH: HermiT (the OWL reasoner) needs one."; echo "Install it with:  sudo apt-get install default-jre-headless"; echo; exit 1; }
	@echo "affordance-irl installed in $(VENV) (java: $$(java -version 2>&1 | head -n 1))"

test:
	$(BIN)/python -m pytest -q

# the edit-test loop: no Java, no server processes (see tests/conftest.py)
test-fast:
	$(BIN)/python -m pytest -q -m "not java and not server"

serve:
	$(BIN)/affirl serve

clients:
	VENV=$(VENV) bash clients/generate.sh

fuzz:
	VENV=$(VENV) bash tools/fuzz.sh

bench:
	$(BIN)/affirl bench --json bench.json

# ruff, the layers (import-linter, contracts in pyproject.toml) and the types (mypy)
lint:
	$(BIN)/ruff check service irl ontology mln_rules tests
	$(BIN)/ruff format --check service irl ontology mln_rules tests
	$(BIN)/lint-imports
	$(BIN)/mypy

clean:
	rm -rf $(VENV) .pytest_cache build *.egg-info
