"""eeball: early-exit ball perception for the NAO V6 (RoboCup SPL).

Subpackages:

- ``eeball.sim``: scene simulator (camera images with ground truth, LCM scenarios)
- ``eeball.nn``: the Keras early-exit ball CNN and its export to the C++ engine
- ``eeball.training``: dataset building, training, hard-negative mining, model export
- ``eeball.evaluation``: evaluation of the shipped networks and the candidate stage
- ``eeball.bus``: LCM helpers (generated types, processes, network namespaces, frame pools)
- ``eeball.tools``: command-line tools on the running stack (listen, replay, demo, benchmarks)
- ``eeball.imaging``: ``image_t`` messages from numpy images
- ``eeball.paths``: where the repository, its configs and models, and the build are
"""
__version__ = "0.1.0"
