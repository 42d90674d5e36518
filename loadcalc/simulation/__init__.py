"""Time simulation of the hydraulically driven linkage: arrays, initial state, integration,
time histories."""
