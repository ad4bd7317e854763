"""Analysis of stored fronts: indicators, comparisons, the rules that choose one point."""
