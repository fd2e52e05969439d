"""The engine: run description, geometry and placement, collision rules and the event loop (numba kernels), the engine, the runner, run files."""
