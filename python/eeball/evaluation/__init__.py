"""Evaluation: the shipped networks on a dataset (``evaluate``), the candidate stage
(``candidates_eval``) and percept-against-ground-truth matching (``matching``)."""
