"""Non-linear neighbourhood operations: morphology, rank, statistics, generic windows."""

__all__: list[str] = []
