"""The numeric model: generated code for the symbolic model, its disk cache, the array layouts and
the compiled kernels, the bound model.

Role: turning the symbolic model into compiled functions of numbers (writes the model cache).
May import: mechanics, config, physics, core.
"""
