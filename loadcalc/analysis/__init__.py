"""Analyses of one machine on the numeric model: assembly and poses, workspace, reach, hydraulic
stiffness and clamped modes, pin reactions, tool motion, the boom-stick-bucket chain of [H].

Role: what a machine does at a pose or along a path, without time integration.
May import: numeric, mechanics, config, physics, core.
"""
