"""Core services every stage may use: the error types, atomic file writes, the one compiled-or-
Python switch for kernels, small dense LU and Cholesky kernels.

Role: the shared foundation (no physics, no model).
May import: nothing of loadcalc.
"""
