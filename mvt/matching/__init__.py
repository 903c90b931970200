"""Feature tracking and matching: ZNCC, template search, subpixel peaks."""

__all__: list[str] = []
