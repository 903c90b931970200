"""(being written: see the display and file issues).

Module names differ from function names so that the star imports of __init__ cannot shadow a
submodule.
"""

__all__: list[str] = []
