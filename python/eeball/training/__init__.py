"""Training pipeline of the early-exit ball CNN: dataset IO, loss, augmentation,
threshold calibration, metrics. See docs/training.md."""
