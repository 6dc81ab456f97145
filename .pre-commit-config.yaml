# pre-commit install   (then the hooks run on every commit; `pre-commit run --all-files` by hand)
# ruff's rev matches the ruff==0.17.7 pin of the test extra in setup.cfg: change both together.
repos:
  - repo: https://github.com/astral-sh/ruff-pre-commit
    rev: v0.17.7
    hooks:
      # the linter, as `ruff check` (settings in pyproject.toml); `ruff-check` is the hook's
      # current name for what older revs called `ruff`
      - id: ruff-check
      - id: ruff-format
  - repo: https://github.com/pre-commit/pre-commit-hooks
    rev: v5.0.0
    hooks:
      - id: end-of-file-fixer
        # the benchmarks write their JSON results without a final newline
        exclude: ^benchmarks/results/
      - id: trailing-whitespace
        args: [--markdown-linebreak-ext=md]
      - id: check-yaml
