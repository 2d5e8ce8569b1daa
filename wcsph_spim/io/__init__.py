"""Run outputs: particle fields (XDMF + HDF5), probe CSV, run summary (JSON)."""
