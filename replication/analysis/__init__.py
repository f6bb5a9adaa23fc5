"""Analysis of finished trials: statistics (stats), figures (figures), claim tables and the report\n(report), regenerated report vs committed paper/ (compare). Imports no task, method or network."""
