"""Leads: investigations of the thesis's printed numbers the model misses.

One module per chapter; each lead states the hypothesis record it tests
(:mod:`railvib.thesis.errata`) and never changes how the scorecard computes
an entry.
"""
