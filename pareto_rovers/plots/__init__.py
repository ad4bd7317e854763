"""Figures: for each, a data step (a NamedTuple, what tests check) and a draw step.

Figures are built on :class:`matplotlib.figure.Figure` directly (the Agg canvas), never
through pyplot, so nothing here touches global matplotlib state.
"""
