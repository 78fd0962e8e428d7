# Conda / Binder environment for artanim. Kept consistent with pyproject.toml
# by tests/test_packaging.py: every dependency there is listed here.
name: artanim
channels:
  - conda-forge
dependencies:
  - python>=3.10
  - pip
  # runtime
  - numpy>=1.24
  - matplotlib>=3.7
  - ipywidgets>=8.0
  - ipympl>=0.9
  - jupyterlab>=4.0
  - nbformat>=5.9
  - nbclient>=0.8
  - copydetect>=0.5
  # development and tests
  - pytest>=7.4
  - nbval>=0.11
  - hypothesis>=6.80
  - scipy>=1.14
  - ruff>=0.4
  - playwright>=1.40
  - nbgrader>=0.9.6
  - pip:
      - -e .
