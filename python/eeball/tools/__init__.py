"""Command-line tools on the running stack: listen, replay, demo, soak, e2e and CNN benchmarks."""
