"""Benchmarks of the engine: throughput, accuracy against cost, stress runs, and their summary."""
