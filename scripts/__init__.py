"""Scripts that make the data files the notebooks read (run from the repository root)."""
