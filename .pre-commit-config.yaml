# The same checks as `make lint` (which CI runs), before each commit: pre-commit install
repos:
  - repo: local
    hooks:
      - id: make-lint
        name: make lint (ruff check, ruff format --check, lint-imports, mypy)
        entry: make lint
        language: system
        pass_filenames: false
