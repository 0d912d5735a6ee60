"""Benchmarks (`make bench`): every bench_*.py module's main() contributes a report section."""
