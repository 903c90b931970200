"""One module per chapter; each defines checks with ``@validation.harness.check``."""
