"""Live view of the running stack on rerun (https://rerun.io): both camera images with the
candidate boxes coloured by the detector's decision and the accepted ball, the ball model and
the robot on a field plot, per-module timing over time.

Fed from LCM live or from an lcm-logger log; recorded to an ``.rrd`` file (headless), served
to a browser, or shown in the native viewer. ``eeball-view --help`` / ``python -m eeball.viewer``;
see docs/viewer.md.

- ``eeball.viewer.cli``: the command line (``main``)
- ``eeball.viewer.view``: ``StackView``, LCM messages -> rerun entities, and the blueprint
- ``eeball.viewer.sources``: messages from a live LCM bus or an lcm-logger file
- ``eeball.viewer.images``: ``image_t`` -> RGB / JPEG
- ``eeball.viewer.field``: the SPL field lines
"""
