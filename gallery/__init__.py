"""gallery: static HTML galleries of runs and of scored files."""
