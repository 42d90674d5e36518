"""Numeric model: generated code for the symbolic model, its disk cache, and the bound model."""
