"""Code generation: NumPy kernels and LaTeX from derivations (needs the 'derive' extra)."""
