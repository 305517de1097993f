# Cross-module scenario regressions (worlds flown end to end).
