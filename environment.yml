# Conda environment for developing artanim: the course, its tests and the linter
# (`conda env create -f environment.yml`). Students and Binder use binder/environment.yml,
# the runtime only. tests/test_packaging.py keeps both equal to pyproject.toml: every
# dependency there is listed here with the same bound.
name: artanim
channels:
  - conda-forge
dependencies:
  # An exact minor version: repo2docker reads only `python=X.Y` (not `>=`) as a pin.
  - python=3.11
  - pip
  # runtime
  - numpy>=1.24
  - matplotlib>=3.7
  - ipywidgets>=8.0
  - ipympl>=0.9
  - jupyterlab>=4.0
  - nbformat>=5.9
  - nbclient>=0.8
  # test
  - pytest>=7.4
  - nbval>=0.11
  - hypothesis>=6.80
  - scipy>=1.14
  - playwright>=1.40
  - pytransform3d>=3.6
  - nbgrader>=0.9.6
  # lint
  - ruff>=0.4
  - pip:
      # test; conda-forge calls this package "quaternion", PyPI "numpy-quaternion"
      - numpy-quaternion>=2024.0
      # test; a BVH reader used as an oracle (not on conda-forge)
      - bvhtoolbox>=0.1.3
      # test; a second BVH reader used as an oracle, for position channels (installed from PyPI)
      - bvhio>=1.5
      # grade; copy detection (not on conda-forge)
      - copydetect>=0.5
      - -e .
