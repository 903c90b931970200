"""(being written: see the features issue)."""

__all__: list[str] = []
