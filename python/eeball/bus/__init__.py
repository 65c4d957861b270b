"""LCM helpers: the generated types (``spl``), starting the project's processes, private
network namespaces, /proc statistics and pools of pre-rendered camera frames."""
