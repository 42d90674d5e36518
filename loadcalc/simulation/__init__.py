"""Time simulation of the hydraulically driven linkage: the prepared case (arrays, initial pose and
state), integration, the dig phases, time histories.

Role: the motion in time of one case.
May import: analysis, numeric, mechanics, config, physics, core.
"""
