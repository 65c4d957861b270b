"""Keras model of the paper's ball CNN (+ early exit) and its export to the C++ engine."""
