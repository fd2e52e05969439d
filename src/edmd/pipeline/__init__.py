"""The pipeline's logic, without Snakemake: scenes and config checks, the stages' functions, claims, manuscript, sweeps, tables and arrays."""
