"""Training pipeline of the early-exit ball CNN (issue 5): dataset IO, loss, augmentation,
threshold calibration, metrics. See docs/training.md."""
