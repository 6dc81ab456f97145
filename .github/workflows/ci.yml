# For contributors: the hosted runner runs .ci/run, the reference, on Python 3.11 and 3.12.
name: CI
on:
  push:
  pull_request:
jobs:
  ci:
    runs-on: ubuntu-latest
    timeout-minutes: 90
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        id: py311
        with:
          python-version: "3.11"
      - uses: actions/setup-python@v5
        id: py312
        with:
          python-version: "3.12"
      - name: .ci/run (tests on both, then notebooks, docs and ruff)
        run: bash .ci/run
        env:
          MDSLIDE_CI_PYTHONS: ${{ steps.py311.outputs.python-path }} ${{ steps.py312.outputs.python-path }}
