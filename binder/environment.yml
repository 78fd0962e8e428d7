# Binder (repo2docker) environment: the course's runtime only, so a launch builds fast.
# No local pip requirement here, so repo2docker can build and cache this environment before
# it copies the repository; binder/postBuild then installs the course itself.
# tests/test_packaging.py keeps this list equal to pyproject.toml's `dependencies`.
name: artanim
channels:
  - conda-forge
dependencies:
  # An exact minor version: repo2docker reads only `python=X.Y` (not `>=`) as a pin.
  - python=3.11
  - numpy>=1.24
  - matplotlib>=3.7
  - ipywidgets>=8.0
  - ipympl>=0.9
  - jupyterlab>=4.0
  - nbformat>=5.9
  - nbclient>=0.8
