"""Loads at rest through the same model: equilibrium of a pose (and on a stop block), axle support,
breakout, tipping and lift capacity, the relief stall over the workspace, catalogue cases.

Role: static load cases of a loader.
May import: simulation, analysis, numeric, mechanics, config, physics, core.
"""
