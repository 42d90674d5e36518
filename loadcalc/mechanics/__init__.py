"""The linkage as mechanics: topology (graph and coordinates), the symbolic Kane equations, the
stop-block geometry.

Role: the equations of motion as symbols: no numbers bound, no files.
May import: config, physics, core.
"""
