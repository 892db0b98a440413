"""Reports: comparison sheets (matplotlib)."""
