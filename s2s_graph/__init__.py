"""s2s_graph: a small dataflow engine of pure, cached nodes (zarr artifacts, Dask execution)."""
from __future__ import annotations

__version__ = "0.1.0"
