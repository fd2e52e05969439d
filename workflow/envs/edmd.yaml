# Declared for `snakemake --sdm conda`; README and CI use the venv from environment-pip.txt.
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python=3.11
  - numpy=2.4.6
  - scipy=1.17.1
  - numba=0.68.1
  - pandas=3.1.0
  - h5py=3.16.0
  - matplotlib=3.11.2
  - pyyaml=6.0.4
  - pip
  - pip:
      - -e ../..
