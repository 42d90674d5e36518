"""Load tables (channels, peaks with concurrent values) and the result store (HDF5, CSV)."""
