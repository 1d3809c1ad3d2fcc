"""Rational-function numerics: frequency responses and exact band peaks of N(s)/D(s)
(:mod:`core.rational.response`), exact H2 norms and the ISO 2631-1 Wk weighting (:mod:`core.rational.h2`).
"""
