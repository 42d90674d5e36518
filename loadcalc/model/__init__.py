"""Linkage model: topology (graph and coordinates) and the symbolic Kane equations."""
