from eeball.viewer.cli import main

raise SystemExit(main())
